#include "util/files.hpp"
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace tt {

namespace {

constexpr size_t kBufferSize = 1 << 16;

std::string folderOf(const std::string& path) {
    const std::filesystem::path p(path);
    return p.parent_path().empty() ? std::string(".") : p.parent_path().string();
}

// The mode a new file gets from open(…, 0666): the umask applies.
mode_t newFileMode() {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return 0666 & ~mask;
}

// The permission bits to give the replacement of `path`.
mode_t targetMode(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
    return newFileMode();
}

bool gDurable = true;

void syncFolder(const std::string& folder) {
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);   // best effort: some file systems refuse fsync on a folder
    ::close(fd);
}

}  // namespace

AtomicFile::~AtomicFile() { discard(); }

std::string AtomicFile::open(const std::string& path) {
    discard();
    path_ = path;
    error_.clear();
    buf_.clear();
    const std::filesystem::path target(path);
    std::string tmpl = folderOf(path) + "/." + target.filename().string() + ".tmp.XXXXXX";
    const int fd = ::mkostemp(tmpl.data(), O_CLOEXEC);
    if (fd < 0)
        return error_ = "cannot create a temporary file for " + path + " in the folder " + folderOf(path) + ": " +
                        std::strerror(errno);
    fd_ = fd;
    tmp_ = tmpl;
    buf_.reserve(kBufferSize);
    return "";
}

std::string AtomicFile::writeAll(std::string_view text) {
    size_t done = 0;
    while (error_.empty() && done < text.size()) {
        const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) error_ = "cannot write " + path_ + ": " + std::strerror(n < 0 ? errno : ENOSPC);
        else done += static_cast<size_t>(n);
    }
    return error_;
}

std::string AtomicFile::flush() {
    writeAll(buf_);
    buf_.clear();
    return error_;
}

std::string AtomicFile::write(std::string_view text) {
    if (fd_ < 0) return error_.empty() ? error_ = "cannot write " + path_ + ": not open" : error_;
    if (!error_.empty()) return error_;
    if (buf_.size() + text.size() > kBufferSize && !flush().empty()) return error_;
    if (text.size() >= kBufferSize) return writeAll(text);   // large texts go straight through
    buf_.append(text);
    return error_;
}

std::string AtomicFile::commit(bool durable) {
    if (fd_ < 0) return error_.empty() ? "cannot write " + path_ + ": not open" : error_;
    flush();
    if (error_.empty() && ::fchmod(fd_, targetMode(path_)) != 0)
        error_ = "cannot set the permissions of " + path_ + ": " + std::strerror(errno);
    if (error_.empty() && gDurable && ::fsync(fd_) != 0) error_ = "cannot write " + path_ + ": " + std::strerror(errno);
    if (::close(fd_) != 0 && error_.empty()) error_ = "cannot write " + path_ + ": " + std::strerror(errno);
    fd_ = -1;
    if (error_.empty() && std::rename(tmp_.c_str(), path_.c_str()) != 0)
        error_ = "cannot rename " + tmp_ + " to " + path_ + ": " + std::strerror(errno);
    if (!error_.empty()) {
        ::unlink(tmp_.c_str());
        tmp_.clear();
        return error_;
    }
    tmp_.clear();
    if (durable && gDurable) syncFolder(folderOf(path_));
    return "";
}

void AtomicFile::discard() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
    tmp_.clear();
    buf_.clear();
}

void setDurableWrites(bool on) { gDurable = on; }
bool durableWrites() { return gDurable; }

std::string writeFileAtomic(const std::string& path, const std::string& content, const AtomicOptions& options) {
    AtomicFile f;
    if (std::string err = f.open(path); !err.empty()) return err;
    if (std::string err = f.write(content); !err.empty()) return err;
    return f.commit(options.syncFolder);
}

std::string outputPrefix(const std::string& deckPath) {
    const size_t slash = deckPath.find_last_of('/');
    const size_t dot = deckPath.find_last_of('.');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) return deckPath.substr(0, dot);
    return deckPath;
}

std::string canonicalTarget(const std::string& path) {
    std::error_code ec;
    const std::filesystem::path p(path);
    const std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
    return ec ? path : c.string();
}

bool readFile(const std::string& path, std::string& content) {
    std::ifstream is(path, std::ios::binary);
    if (!is) return false;
    std::ostringstream ss;
    ss << is.rdbuf();
    content = ss.str();
    return true;
}

}  // namespace tt
