// dlopen/dlsym of USER controller libraries.
#include "ctrl/user_lib.hpp"
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <string_view>
#include <sys/stat.h>
#include <unistd.h>
#include <fmt/format.h>

namespace tt {

namespace {

#if UINTPTR_MAX == 0xffffffffffffffffu
using Ehdr = Elf64_Ehdr;
using Shdr = Elf64_Shdr;
using Sym = Elf64_Sym;
constexpr unsigned char kClass = ELFCLASS64;
#define TT_ELF_ST_TYPE ELF64_ST_TYPE
#define TT_ELF_ST_BIND ELF64_ST_BIND
#define TT_ELF_ST_VISIBILITY ELF64_ST_VISIBILITY
#else
using Ehdr = Elf32_Ehdr;
using Shdr = Elf32_Shdr;
using Sym = Elf32_Sym;
constexpr unsigned char kClass = ELFCLASS32;
#define TT_ELF_ST_TYPE ELF32_ST_TYPE
#define TT_ELF_ST_BIND ELF32_ST_BIND
#define TT_ELF_ST_VISIBILITY ELF32_ST_VISIBILITY
#endif

// This machine's ELF machine code (what dlopen would accept).
constexpr int nativeMachine() {
#if defined(__x86_64__)
    return EM_X86_64;
#elif defined(__aarch64__)
    return EM_AARCH64;
#elif defined(__i386__)
    return EM_386;
#elif defined(__arm__)
    return EM_ARM;
#elif defined(__riscv)
    return EM_RISCV;
#elif defined(__powerpc64__)
    return EM_PPC64;
#elif defined(__s390x__)
    return EM_S390;
#else
    return -1;   // unknown: the machine is not checked
#endif
}

constexpr unsigned char nativeData() {
    return __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;
}

// A shared object's dynamic symbol table, read from its bytes.
struct DynamicSymbols {
    const std::string& bytes;

    template <class T>
    const T* at(uint64_t offset, uint64_t count = 1) const {
        if (offset > bytes.size() || count > (bytes.size() - offset) / sizeof(T)) return nullptr;
        return reinterpret_cast<const T*>(bytes.data() + offset);
    }
};

// "" or why `bytes` is not a shared object dlopen on this machine would take.
std::string headerProblem(const std::string& bytes) {
    if (bytes.size() < sizeof(Ehdr) || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0)
        return "not an ELF file (build the library with cc -fPIC -shared)";
    Ehdr h;
    std::memcpy(&h, bytes.data(), sizeof h);
    if (h.e_ident[EI_CLASS] != kClass || h.e_ident[EI_DATA] != nativeData())
        return fmt::format("an ELF file of another class or byte order than this machine's (build it here with cc -fPIC -shared)");
    if (nativeMachine() >= 0 && h.e_machine != nativeMachine())
        return fmt::format("an ELF file for another machine (e_machine {}; build it here with cc -fPIC -shared)", h.e_machine);
    if (h.e_type != ET_DYN) return "an ELF file but not a shared object (build it with cc -fPIC -shared)";
    return "";
}

enum class Lookup { Function, NotFunction, Missing, NoTable };

// Looks `symbol` up in the .dynsym section (the table dlsym searches).
Lookup findDynamicSymbol(const std::string& bytes, const std::string& symbol) {
    Ehdr h;
    std::memcpy(&h, bytes.data(), sizeof h);
    if (h.e_shentsize != sizeof(Shdr)) return Lookup::NoTable;
    const DynamicSymbols d{bytes};
    const Shdr* sec = d.at<Shdr>(h.e_shoff, h.e_shnum);
    if (!sec) return Lookup::NoTable;
    bool any = false;
    for (size_t i = 0; i < h.e_shnum; ++i) {
        if (sec[i].sh_type != SHT_DYNSYM || sec[i].sh_link >= h.e_shnum || sec[i].sh_entsize != sizeof(Sym)) continue;
        const Shdr& str = sec[sec[i].sh_link];
        const Sym* syms = d.at<Sym>(sec[i].sh_offset, sec[i].sh_size / sizeof(Sym));
        const char* names = d.at<char>(str.sh_offset, str.sh_size);
        if (!syms || !names) return Lookup::NoTable;
        any = true;
        for (size_t k = 0; k < sec[i].sh_size / sizeof(Sym); ++k) {
            const Sym& s = syms[k];
            if (s.st_name >= str.sh_size || s.st_shndx == SHN_UNDEF) continue;
            const size_t len = ::strnlen(names + s.st_name, str.sh_size - s.st_name);
            if (std::string_view(names + s.st_name, len) != symbol) continue;
            const int bind = TT_ELF_ST_BIND(s.st_info), vis = TT_ELF_ST_VISIBILITY(s.st_other);
            if ((bind != STB_GLOBAL && bind != STB_WEAK) || (vis != STV_DEFAULT && vis != STV_PROTECTED)) continue;
            const int type = TT_ELF_ST_TYPE(s.st_info);
            return type == STT_FUNC || type == STT_GNU_IFUNC ? Lookup::Function : Lookup::NotFunction;
        }
    }
    return any ? Lookup::Missing : Lookup::NoTable;
}

// A deck's library path as dlopen is given it: a bare name means a file here.
std::string libraryFile(const std::string& path) {
    return path.find('/') == std::string::npos ? "./" + path : path;
}

}  // namespace

std::string inspectUserLibrary(const std::string& path, const std::string& symbol) {
    const std::string file = libraryFile(path);
    const std::string cannot = fmt::format("cannot load library \"{}\": ", path);
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0)
        return cannot + std::strerror(errno) + " (build it, or correct the path: it is relative to the deck file)";
    if (!S_ISREG(st.st_mode)) return cannot + "not a regular file";
    // the whole file is read: a bound keeps a wrong path from exhausting memory
    constexpr off_t kMaxLibraryBytes = off_t{1} << 30;
    if (st.st_size > kMaxLibraryBytes) return cannot + "larger than 1 GiB: not a controller library";
    // O_NONBLOCK: a file replaced by a FIFO after the stat cannot block the check
    const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return cannot + std::strerror(errno);
    std::string bytes(static_cast<size_t>(st.st_size), '\0');
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        done += static_cast<size_t>(n);
    }
    ::close(fd);
    bytes.resize(done);
    if (const std::string bad = headerProblem(bytes); !bad.empty()) return cannot + bad;
    switch (findDynamicSymbol(bytes, symbol)) {
    case Lookup::Function: return "";
    case Lookup::NotFunction:
        return fmt::format("symbol \"{}\" in \"{}\" is not a function: name the library's tt_user_entry function "
                           "(the one returning its tt_user_table)", symbol, path);
    case Lookup::Missing:
        return fmt::format("symbol \"{}\" not found in \"{}\": name the library's tt_user_entry function, "
                           "exported (not static)", symbol, path);
    case Lookup::NoTable: break;
    }
    return cannot + "it has no readable dynamic symbol table (build it with cc -fPIC -shared)";
}

std::unique_ptr<UserLib> UserLib::load(const std::string& path, const std::string& symbol, std::string& error) {
    // nothing of the library runs (constructors, the entry) before the file
    // is known to be a shared object exporting `symbol` as a function
    error = inspectUserLibrary(path, symbol);
    if (!error.empty()) return nullptr;
    // dlopen searches the library path for a bare name; a deck means a file.
    const std::string file = libraryFile(path);
    void* h = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char* why = dlerror();
        error = fmt::format("cannot load library \"{}\": {}", path, why ? why : "unknown reason");
        return nullptr;
    }
    std::unique_ptr<UserLib> lib(new UserLib);
    lib->handle_ = h;
    dlerror();
    void* sym = dlsym(h, symbol.c_str());
    if (!sym) {
        error = fmt::format("symbol \"{}\" not found in \"{}\"", symbol, path);
        return nullptr;
    }
    // POSIX guarantees that a data pointer from dlsym converts to a function pointer.
    const tt_user_entry entry = reinterpret_cast<tt_user_entry>(sym);
    lib->table_ = entry();
    if (!lib->table_) {
        error = fmt::format("\"{}\" in \"{}\" returned no table", symbol, path);
        return nullptr;
    }
    if (lib->table_->api_version != TT_USER_API_VERSION) {
        error = fmt::format("\"{}\" in \"{}\" has API version {}, expected {}", symbol, path,
                            lib->table_->api_version, TT_USER_API_VERSION);
        return nullptr;
    }
    if (!lib->table_->output) {
        error = fmt::format("\"{}\" in \"{}\" has no output function", symbol, path);
        return nullptr;
    }
    return lib;
}

std::string_view userMessage(const tt_user_block& b) {
    return std::string_view(b.msg, ::strnlen(b.msg, sizeof b.msg));
}

UserLib::~UserLib() {
    if (handle_) dlclose(handle_);
}

std::string checkUserSizes(const tt_user_table& t, const UserSpec& card, const UserLibSpec& lib) {
    const struct { const char* name; int lib, card; } sizes[] = {
        {"NIN", t.nin, card.nin}, {"NOUT", t.nout, card.nout}, {"NSTATE", t.nstate, card.nstate}};
    for (const auto& s : sizes)
        if (s.lib != TT_USER_ANY && s.lib != s.card)
            return fmt::format("USER {}: library \"{}\" symbol \"{}\" has {} {}, the USER card says {}", card.id,
                               lib.path, lib.symbol, s.name, s.lib, s.card);
    return {};
}

}  // namespace tt
