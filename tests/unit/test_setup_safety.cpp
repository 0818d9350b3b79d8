// The setup core's safety (issue 18): cards of repeated fields asked and
// edited without reading past the catalogue, the journal's crash marker and
// recovery choices, a deck changed on disk while open.
#include <doctest/doctest.h>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>
#include "core/catalogue.hpp"
#include "core/document.hpp"
#include "core/question.hpp"
#include "core/runner.hpp"
#include "core/session.hpp"
#include "core/wizard.hpp"
#include "setup_fixture.hpp"

using namespace tt::setup;
namespace fs = std::filesystem;
using tt::test::ScriptAsker;

namespace {

std::string scratch(const std::string& name) { return tt::test::scratchDeck("safety", name); }

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

const char* kPendulum =
    "TITLE   p\n"
    "BODY    1           RIGID       2.0         0.0         -0.5        0.0\n"
    "+       0.01        0.01        0.001\n"
    "HINGE   1           0           0\n"
    "HROT    1           1.0         0.0         0.0\n"
    "TIME                1.0         0.01\n";

Document loaded(const std::string& path, const std::string& text) {
    writeText(path, text);
    Document doc(path);
    tt::Diagnostics d;
    REQUIRE(doc.load(d));
    return doc;
}

}  // namespace

TEST_CASE("safety: every card of repeated fields is asked and edited without reading past its fixed fields") {
    Document doc = loaded(scratch("rep.dat"), kPendulum);
    // OUTPUT (no fixed field): two names on one card, no count asked.
    ScriptAsker out{"H1.Q1 H1.U1"};
    Item o = Wizard(doc, out).askCard("OUTPUT");
    CHECK(o.fields == std::vector<std::string>{"H1.Q1", "H1.U1"});
    CHECK(out.asked.size() == 1);
    // Editing it: one question per name, labelled by the first name.
    ScriptAsker edit{"", "H1.Q1"};
    Item e = Wizard(doc, edit).askCard("OUTPUT", &o, 0);
    CHECK(e.fields == std::vector<std::string>{"H1.Q1", "H1.Q1"});
    REQUIRE(edit.asked.size() == 2);
    CHECK(edit.asked[1].prompt.rfind("OUTPUT H1.Q1 NAME", 0) == 0);
    // USERPAR (one fixed field, then parameters) edited field by field.
    doc.add(makeCard("USER", {"1", "1", "1"}));
    Item p = makeCard("USERPAR", {"1", "0.5", "2.0", "3.0"});
    ScriptAsker par{"", "", "", "4.0"};
    CHECK(Wizard(doc, par).askCard("USERPAR", &p, 0).fields == std::vector<std::string>{"1", "0.5", "2.0", "4.0"});
    // SS (coefficients after a blank PERIOD ... field 5): NX 1, NU 1, NY 1 -> A, B, C, D.
    ScriptAsker ss{"", "1", "1", "1", "", "-1", "1", "2", "0"};
    Item s = Wizard(doc, ss).askCard("SS");
    CHECK(s.fields == std::vector<std::string>{"1", "1", "1", "1", "", "", "-1", "1", "2", "0"});
    // Editing a TF leaves the first line's blank fields 4-6 alone (deck.md §6).
    Item tf = makeCard("TF", {"1", "0", "1", "", "", "", "1.0", "1.0", "2.0"});
    ScriptAsker tfe{"", "", "", "", "", ""};
    CHECK(Wizard(doc, tfe).askCard("TF", &tf, 0).fields == tf.fields);
    CHECK(tfe.asked.size() == 6);
}

TEST_CASE("safety: a crash marks the answer it happened on; recovery offers the answers before it") {
    std::string path = scratch("crash.dat");
    fs::remove(path + ".journal");
    fs::remove(path + ".journal.old");
    pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        Journal j(path);
        j.armCrashMarker();
        ScriptAsker inner{"a", "b", "c"};
        JournalAsker ui(inner, j);
        Question q{"q", "", "", {}, {}};
        for (int i = 0; i < 3; ++i) ui.line(q);
        std::raise(SIGSEGV);
        _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    Journal j(path);
    CHECK(j.lines() == std::vector<std::string>{"a", "b", "c"});
    CHECK(j.crashedAt() == 3);
    // On a terminal: asked, "but-last" the default; Enter takes it.
    ScriptAsker ask{""};
    std::string note;
    std::vector<std::string> replay = recoverJournal(ask, j, RecoverMode::Ask, note);
    CHECK(replay == std::vector<std::string>{"a", "b"});
    REQUIRE(ask.asked.size() == 1);
    CHECK(ask.asked[0].dflt == "but-last");
    CHECK(ask.asked[0].prompt.find("treeset crashed on answer 3, \"c\"") != std::string::npos);
    // The journal now holds the two answers replayed (no marker), all three kept aside.
    CHECK(j.lines() == std::vector<std::string>{"a", "b"});
    CHECK(j.crashedAt() == 0);
    CHECK(readText(path + ".journal.old").find("a\nb\nc\n") == 0);
}

TEST_CASE("safety: recovery modes: Keep leaves the journal unread and unjournalled, Fresh keeps it aside") {
    std::string path = scratch("modes.dat");
    fs::remove(path);
    for (const char* old : {".journal.old", ".journal.old.2"}) fs::remove(path + old);
    writeText(path + ".journal", "x\ny\n");
    Journal keep(path);
    ScriptAsker none{};
    std::string note;
    CHECK(recoverJournal(none, keep, RecoverMode::Keep, note).empty());
    CHECK(none.asked.empty());
    CHECK(note.find("not recovered") != std::string::npos);
    keep.append("z");   // this session is not journalled: the old answers stay as they were
    keep.clear();
    CHECK(readText(path + ".journal") == "x\ny\n");
    Journal fresh(path);
    CHECK(recoverJournal(none, fresh, RecoverMode::Fresh, note).empty());
    CHECK_FALSE(fs::exists(path + ".journal"));
    CHECK(readText(path + ".journal.old") == "x\ny\n");
    // A second one does not overwrite the first kept journal.
    writeText(path + ".journal", "w\n");
    Journal again(path);
    CHECK(recoverJournal(none, again, RecoverMode::Fresh, note).empty());
    CHECK(readText(path + ".journal.old.2") == "w\n");
    CHECK(readText(path + ".journal.old") == "x\ny\n");
}

TEST_CASE("safety: a deck changed on disk while open is not overwritten without asking") {
    std::string path = scratch("changed.dat");
    fs::remove(path + ".bak");
    Document doc = loaded(path, kPendulum);
    CHECK_FALSE(changedOnDisk(doc));
    std::string theirs = std::string(kPendulum) + "GRAVITY 0.0         0.0         -9.81\n";
    writeText(path, theirs);
    CHECK(changedOnDisk(doc));
    // "save": the review's Save? yes, then overwrite? no: nothing written.
    ScriptAsker no{"yes", "no"};
    Session s1(doc, no);
    s1.command("save");
    CHECK(readText(path) == theirs);
    CHECK_FALSE(no.errors.empty());
    // yes: saved, the version on disk kept as .bak.
    ScriptAsker yes{"yes", "yes"};
    Session s2(doc, yes);
    s2.command("save");
    CHECK(readText(path) == kPendulum);
    CHECK(readText(path + ".bak") == theirs);
    CHECK_FALSE(changedOnDisk(doc));
}

TEST_CASE("safety: the tail of a listing keeps the time-history table's header row") {
    std::string path = scratch("tail.out");
    std::string text = "TIME HISTORIES\n=====\n          TIME         H1.Q1\n";
    for (int i = 0; i < 10; ++i) text += "  " + std::to_string(i) + ".0  0.5\n";
    writeText(path, text);
    std::vector<std::string> t = listingTail(path, 3);
    CHECK(t == std::vector<std::string>{"          TIME         H1.Q1", "   ...", "  7.0  0.5", "  8.0  0.5", "  9.0  0.5"});
    // When the header is within the tail, nothing is added.
    std::vector<std::string> all = listingTail(path, 50);
    CHECK(all.size() == 13);
    CHECK(all[2] == "          TIME         H1.Q1");
}

TEST_CASE("safety: a crash in a session that kept an old journal unread leaves that journal alone") {
    std::string path = scratch("keptcrash.dat");
    writeText(path + ".journal", "x\n");
    pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        Journal j(path);
        ScriptAsker none{};
        std::string note;
        recoverJournal(none, j, RecoverMode::Keep, note);
        j.armCrashMarker();
        ScriptAsker inner{"a"};
        JournalAsker ui(inner, j);
        Question q{"q", "", "", {}, {}};
        ui.line(q);
        std::raise(SIGSEGV);
        _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    CHECK(readText(path + ".journal") == "x\n");
}
