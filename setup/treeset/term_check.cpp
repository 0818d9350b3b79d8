// Whether curses can drive the terminal: a terminal type terminfo knows, with
// cursor addressing and clearing (TERM=dumb has neither). Kept apart from
// curses_ui.cpp because <term.h> defines macros that clash with its names.
#include <curses.h>
#include <string>
#include <term.h>
#include <unistd.h>

bool cursesCanDrive(std::string& why) {
    const char* term = std::getenv("TERM");
    std::string name = term && *term ? term : "";
    if (name.empty()) {
        why = "TERM is not set";
        return false;
    }
    int err = 0;
    if (setupterm(name.c_str(), STDOUT_FILENO, &err) != OK) {
        why = "the terminal type \"" + name + "\" is unknown to terminfo";
        return false;
    }
    auto has = [](const char* cap) {
        const char* s = tigetstr(const_cast<char*>(cap));
        return s != nullptr && s != reinterpret_cast<const char*>(-1);
    };
    bool ok = has("cup") && has("clear");
    del_curterm(cur_term);
    if (!ok) why = "the terminal type \"" + name + "\" cannot move the cursor";
    return ok;
}
