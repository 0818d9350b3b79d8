// File helpers: atomic writes (private temporary file + rename) and path identity.
#pragma once
#include <string>
#include <string_view>

namespace tt {

// A file written under a temporary name in the folder of its target and
// renamed over the target by commit(), so that the final name never holds a
// half-written file. The temporary is made by mkstemp (O_CREAT|O_EXCL), so a
// file or symlink planted at any name is never followed or written. Write
// errors are sticky: the first one is kept and returned by write/commit.
class AtomicFile {
public:
    AtomicFile() = default;
    ~AtomicFile();   // discards the temporary unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // "" or the reason ("cannot create a temporary file for X in folder F: …").
    std::string open(const std::string& path);
    // Buffered; "" or the first write error ("cannot write X: No space left on device").
    std::string write(std::string_view text);
    // Flush, fsync, the target's permission bits (or 0666 less the umask for a
    // new file), rename over the target, fsync the folder (when `durable`).
    // "" or the reason; the temporary is removed on failure.
    std::string commit(bool durable = true);
    // Removes the temporary (nothing of this file reaches the target).
    void discard();
    // Writes the buffer out (the temporary then holds all written so far).
    std::string flush();
    const std::string& error() const { return error_; }
    bool isOpen() const { return fd_ >= 0; }
    const std::string& target() const { return path_; }
    const std::string& temporary() const { return tmp_; }

private:
    std::string writeAll(std::string_view text);
    int fd_ = -1;
    std::string path_, tmp_, buf_, error_;
};

// Whether commits flush the file and its folder to disk (fsync) before and
// after the rename; on by default. Off, a commit is still atomic for every
// reader (rename), but a power cut may leave the new name with an empty file:
// `treetops --no-sync`, for campaign cases, whose runner syncs once per batch.
void setDurableWrites(bool on);
bool durableWrites();

struct AtomicOptions {
    bool syncFolder = true;   // fsync the folder after the rename (durable rename)
};

// Writes `content` to `path` through an AtomicFile. Returns "" or the reason
// (naming the file).
std::string writeFileAtomic(const std::string& path, const std::string& content, const AtomicOptions& options = {});

// The default output prefix of a deck (deck.md §8): its path without the
// extension of its last component ("runs/a.dat" -> "runs/a", "v1.2/deck" kept).
std::string outputPrefix(const std::string& deckPath);

// Canonical form of a path whose file may not exist yet (its folder must).
std::string canonicalTarget(const std::string& path);

// Reads a whole file; false when it cannot be read.
bool readFile(const std::string& path, std::string& content);

}  // namespace tt
