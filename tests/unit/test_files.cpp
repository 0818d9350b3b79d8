// tt::writeFileAtomic / tt::AtomicFile (lib/util/files): the target gets the
// whole text or nothing, planted files at predictable names are not followed,
// the permission bits of a replaced file are kept.
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include "util/files.hpp"

namespace fs = std::filesystem;

namespace {
struct Scratch {
    fs::path dir;
    Scratch() {
        std::string t = (fs::temp_directory_path() / "tt_files.XXXXXX").string();
        dir = ::mkdtemp(t.data());
    }
    ~Scratch() { fs::remove_all(dir); }
    std::string read(const fs::path& p) const {
        std::string s;
        tt::readFile(p.string(), s);
        return s;
    }
};
}  // namespace

TEST_CASE("files: a symlink planted at the old temporary name is neither followed nor removed") {
    Scratch s;
    const fs::path target = s.dir / "run.csv", victim = s.dir / "victim";
    std::ofstream(victim) << "keep\n";
    const fs::path planted = s.dir / ("run.csv.tmp." + std::to_string(::getpid()));
    fs::create_symlink(victim, planted);
    CHECK(tt::writeFileAtomic(target.string(), "TIME\n0\n") == "");
    CHECK(s.read(target) == "TIME\n0\n");
    CHECK(s.read(victim) == "keep\n");
    CHECK(fs::is_symlink(planted));
    int files = 0;
    for (const auto& e : fs::directory_iterator(s.dir)) files += e.path().filename().string().find(".tmp.") != std::string::npos;
    CHECK(files == 1);   // only the planted link: no temporary of ours left
}

TEST_CASE("files: a replaced file keeps its permission bits; a new one gets 0666 less the umask") {
    Scratch s;
    const fs::path target = s.dir / "a.out";
    std::ofstream(target) << "old\n";
    ::chmod(target.c_str(), 0640);
    CHECK(tt::writeFileAtomic(target.string(), "new\n") == "");
    struct stat st {};
    REQUIRE(::stat(target.c_str(), &st) == 0);
    CHECK((st.st_mode & 07777) == 0640);
    CHECK(s.read(target) == "new\n");
    const mode_t old = ::umask(022);
    CHECK(tt::writeFileAtomic((s.dir / "b.out").string(), "x") == "");
    ::umask(old);
    REQUIRE(::stat((s.dir / "b.out").c_str(), &st) == 0);
    CHECK((st.st_mode & 07777) == 0644);
}

TEST_CASE("files: AtomicFile streams large texts and leaves nothing when discarded") {
    Scratch s;
    const fs::path target = s.dir / "big.csv";
    std::string expect;
    {
        tt::AtomicFile f;
        REQUIRE(f.open(target.string()) == "");
        for (int i = 0; i < 20000; ++i) {
            const std::string line = std::to_string(i) + ",0.5\n";
            expect += line;
            CHECK(f.write(line) == "");
        }
        CHECK(!fs::exists(target));   // nothing under the final name before commit
        CHECK(f.commit() == "");
    }
    CHECK(s.read(target) == expect);
    {
        tt::AtomicFile f;
        REQUIRE(f.open((s.dir / "gone.csv").string()) == "");
        CHECK(f.write("x") == "");
    }
    CHECK(!fs::exists(s.dir / "gone.csv"));
    CHECK(std::distance(fs::directory_iterator(s.dir), fs::directory_iterator()) == 1);
}

TEST_CASE("files: a folder that does not exist is named in the error") {
    const std::string err = tt::writeFileAtomic("/no/such/dir/x.dat", "x");
    CHECK(err.find("/no/such/dir/x.dat") != std::string::npos);
    CHECK(err.find("No such file or directory") != std::string::npos);
}

// deck.md §8: PREFIX defaults to the deck's path without its extension.
TEST_CASE("files: the default output prefix drops the last component's extension only") {
    CHECK(tt::outputPrefix("pendulum.dat") == "pendulum");
    CHECK(tt::outputPrefix("runs/a.b.dat") == "runs/a.b");
    CHECK(tt::outputPrefix("v1.2/deck") == "v1.2/deck");   // a dot in a folder name is not an extension
    CHECK(tt::outputPrefix("deck") == "deck");
    CHECK(tt::outputPrefix("/abs/path/x.dat") == "/abs/path/x");
}
