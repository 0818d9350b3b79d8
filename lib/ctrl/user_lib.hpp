// Loading USER controller libraries (USERLIB cards) through dlopen/dlsym; the
// C interface is lib/ctrl/treetops_user.h.
#pragma once
#include <memory>
#include <string>
#include <string_view>
#include "ctrl/treetops_user.h"
#include "model/spec.hpp"

namespace tt {

// Checks, without loading or running anything of it, that `path` is a
// regular, readable ELF shared object of this machine's class, byte order and
// architecture whose dynamic symbol table defines `symbol` as an exported
// function. "" or the sentence (cannot load library "…": <why> / symbol "…"
// not found in "…": … / symbol "…" in "…" is not a function: …). Used by
// treetops --check, and by load() before dlopen.
std::string inspectUserLibrary(const std::string& path, const std::string& symbol);

class UserLib {
public:
    // Opens `path` (a path without '/' is taken relative to the working
    // folder, not searched for) and calls the tt_user_entry `symbol`. On
    // failure returns null and sets `error` to a sentence naming the path and
    // symbol: cannot load library "…": <reason> / symbol "…" not found in "…" /
    // "…" in "…" returned no table / … has API version N, expected M.
    static std::unique_ptr<UserLib> load(const std::string& path, const std::string& symbol, std::string& error);
    ~UserLib();
    UserLib(const UserLib&) = delete;
    UserLib& operator=(const UserLib&) = delete;

    const tt_user_table& table() const { return *table_; }

private:
    UserLib() = default;
    void* handle_ = nullptr;
    const tt_user_table* table_ = nullptr;
};

// The text a block wrote into msg[]: at most TT_USER_MSG_LEN characters, up
// to its terminator if it wrote one (a block that fills the buffer without
// one is cut there, never read past it); "" for an empty message.
std::string_view userMessage(const tt_user_block& b);

// "" when the table's NIN/NOUT/NSTATE accept the USER card, else the message
// (`USER 3: library "x.so" symbol "s" has NIN 2, the card says 3`).
std::string checkUserSizes(const tt_user_table& t, const UserSpec& card, const UserLibSpec& lib);

}  // namespace tt
