#include "core/session.hpp"
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>
#include "core/runner.hpp"
#include "core/wizard.hpp"
#include "deck/document.hpp"
#include "util/format.hpp"
#include "util/files.hpp"

namespace fs = std::filesystem;

namespace tt::setup {

namespace {

// A journal line that is no answer: "\x01crashed at answer N".
constexpr char kMarker = '\x01';
constexpr const char* kCrashTag = "\x01" "crashed at answer ";

volatile std::sig_atomic_t gAnswers = 0;   // answers handed out this session
volatile std::sig_atomic_t gJournalOk = 1; // every answer reached the journal
char gJournalPath[4096];                   // where a crash marker goes ("" = nowhere)
void (*gCrashCleanup)() = nullptr;         // e.g. endwin, before the message

// Async-signal-safe: the marker with the answer count, a line on stderr, then the signal again.
extern "C" void onCrash(int sig) {
    char line[64] = "\x01" "crashed at answer ";
    size_t n = std::strlen(line);
    char digits[16];
    int d = 0;
    for (long v = gAnswers; d == 0 || v > 0; v /= 10) digits[d++] = static_cast<char>('0' + v % 10);
    while (d > 0) line[n++] = digits[--d];
    line[n++] = '\n';
    if (gCrashCleanup) gCrashCleanup();
    if (gJournalPath[0] && gJournalOk) {
        int fd = ::open(gJournalPath, O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd >= 0) {
            ssize_t w = ::write(fd, line, n);
            (void)w;
            ::close(fd);
        }
        const char msg[] = "\ntreeset: internal error (crashed); the answers are kept in the journal: run treeset "
                           "again and recover all but the last (the one it crashed on)\n";
        ssize_t w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)w;
    } else {
        const char msg[] = "\ntreeset: internal error (crashed); this session's answers were not journalled\n";
        ssize_t w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)w;
    }
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

}  // namespace

void noteAnswer() { gAnswers = gAnswers + 1; }

void setCrashCleanup(void (*cleanup)()) { gCrashCleanup = cleanup; }

Journal::Journal(std::string deckPath) : path_(deckPath + ".journal"), deck_(std::move(deckPath)) {}

// Appends never follow a symbolic link planted at the journal's name (O_NOFOLLOW):
// such a journal counts as one that cannot be written.
void Journal::append(const std::string& line) {
    if (disabled_) return;
    const std::string text = line + '\n';
    bool written = false;
    const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
        size_t done = 0;
        while (done < text.size()) {
            const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) break;
            done += static_cast<size_t>(w);
        }
        written = done == text.size();
        written = ::close(fd) == 0 && written;
    }
    if (!written) {
        ok_ = false;
        gJournalOk = 0;
    }
}

void Journal::clear() {
    if (disabled_) return;
    std::error_code ec;
    fs::remove(path_, ec);
}

std::vector<std::string> Journal::lines() const {
    std::ifstream in(path_, std::ios::binary);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);)
        if (l.empty() || l[0] != kMarker) v.push_back(l);
    return v;
}

int Journal::crashedAt() const {
    std::ifstream in(path_, std::ios::binary);
    int at = 0;
    const std::string tag = kCrashTag;
    for (std::string l; std::getline(in, l);)
        if (l.compare(0, tag.size(), tag) == 0) at = parseInteger(l.substr(tag.size())).value_or(0);
    return at;
}

bool Journal::pending() const { return !lines().empty(); }

bool Journal::deckNewer() const {
    std::error_code ec;
    if (!fs::exists(deck_, ec) || !fs::exists(path_, ec)) return false;
    return fs::last_write_time(deck_, ec) > fs::last_write_time(path_, ec);
}

bool Journal::recoverable() const { return pending() && !deckNewer(); }

bool Journal::reset(const std::vector<std::string>& answers) {
    std::string text;
    for (const std::string& a : answers) text += a + "\n";
    if (writeFileAtomic(path_, text).empty()) return true;
    ok_ = false;
    gJournalOk = 0;
    return false;
}

std::string Journal::keepAside() {
    std::string to = path_ + ".old";
    std::error_code ec;
    for (int k = 2; fs::exists(to, ec); ++k) to = path_ + ".old." + std::to_string(k);
    fs::rename(path_, to, ec);
    return ec ? path_ : to;
}

void Journal::armCrashMarker() {
    // A journal kept unread (RecoverMode::Keep) is not this session's: no marker goes there.
    std::snprintf(gJournalPath, sizeof gJournalPath, "%s", disabled_ ? "" : path_.c_str());
    gJournalOk = ok_ ? 1 : 0;
    gAnswers = 0;
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, onCrash);
}

std::string JournalAsker::line(const Question& q) {
    std::string l = inner_.line(q);
    if (held_ > 0) --held_;
    else journal_.append(l);
    noteAnswer();
    return l;
}

std::string JournalNotice::line(const Question& q) {
    std::string l = inner_.line(q);
    if (!journal_.ok() && !journal_.disabled() && !told_) {
        told_ = true;
        inner_.error(fmt::format("cannot write the journal {}: the answers of this session are not kept (is the folder "
                                 "read-only?); save the deck somewhere writable to keep the work",
                                 journal_.path()));
    }
    return l;
}

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string shortQuoted(const std::string& s) { return "\"" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "\""; }

}  // namespace

std::vector<std::string> recoverJournal(Asker& ui, Journal& journal, RecoverMode mode, std::string& note) {
    note.clear();
    if (!journal.pending()) {
        journal.clear();   // empty or only a marker: nothing to lose
        return {};
    }
    std::vector<std::string> lines = journal.lines();
    const size_t n = lines.size();
    const int crashed = journal.crashedAt();
    const size_t safe = crashed > 0 && static_cast<size_t>(crashed) <= n ? crashed - 1 : n - 1;
    std::string about = fmt::format("{} holds {} answers of an unfinished session", journal.path(), n);
    if (crashed > 0 && static_cast<size_t>(crashed) <= n)
        about += fmt::format(" (treeset crashed on answer {}, {})", crashed, shortQuoted(lines[crashed - 1]));
    if (journal.deckNewer()) about += "; the deck was written after them, so they may no longer fit it";
    std::string choice;
    if (mode == RecoverMode::Keep) {
        journal.disable();
        note = about + "; not recovered, as the input is not a terminal: the journal is kept and this session is not "
                       "journalled; run treeset with --recover to replay them, or --fresh to start afresh";
        return {};
    }
    if (mode == RecoverMode::Fresh) choice = "no";
    else if (mode == RecoverMode::Recover) choice = crashed > 0 ? "but-last" : "all";
    else {
        const std::vector<std::string> choices{"all", "but-last", "no"};
        Question q{about + "; recover them?",
                   fmt::format("all: replay the {} answers and go on where the session stopped; but-last: replay the "
                               "first {}{}; no: start afresh (the journal is kept as {}.old)",
                               n, safe, crashed > 0 ? ", without the answer it crashed on" : "", journal.path()),
                   crashed > 0 ? "but-last" : "all", choices, [choices](const std::string& a) {
                       std::string l = lower(a);
                       bool known = l == "yes" || l == "y" || l == "n" ||
                                    std::find(choices.begin(), choices.end(), l) != choices.end();
                       return known ? "" : fmt::format("expected all, but-last or no, got \"{}\"", a);
                   }};
        choice = lower(ask(ui, q));
        if (choice == "yes" || choice == "y") choice = q.dflt;
        if (choice == "n") choice = "no";
    }
    if (choice == "no") {
        note = about + "; not recovered: kept as " + journal.keepAside();
        return {};
    }
    if (choice == "but-last") {
        lines.resize(safe);
        note = fmt::format("{}; replaying the first {} (all {} kept in {})", about, safe, n, journal.keepAside());
    } else {
        note = fmt::format("{}; replaying them", about);
    }
    journal.reset(lines);
    return lines;
}

std::string ReplayAsker::line(const Question& q) {
    if (lines_.empty()) return inner_.line(q);
    std::string l = lines_.front();
    lines_.pop_front();
    inner_.say(fmt::format("{} [{}]: {}", q.prompt, q.display(), l));
    return l;
}

bool changedOnDisk(const Document& doc) {
    std::string now;
    bool exists = readFile(doc.path(), now);
    return exists != doc.hadFile() || (exists && now != doc.diskText());
}

bool saveDeck(Document& doc, std::string& why) {
    Diagnostics d;
    DeckPtr deck = doc.deck(d);
    std::error_code ec;
    fs::path target = fs::absolute(doc.path(), ec);
    std::string canon = fs::weakly_canonical(target, ec).string();
    for (size_t i = 1; i < deck->files.size(); ++i)
        if (deck->files[i].canonical == canon) {
            why = "the deck includes itself";
            return false;
        }
    const bool exists = fs::exists(target, ec);
    // No write bit counts as read-only even for root, whom access() lets write anything.
    const bool noWriteBit = exists && (fs::status(target, ec).permissions() &
                                       (fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write)) == fs::perms::none;
    if (exists && (noWriteBit || ::access(target.c_str(), W_OK) != 0)) {
        why = fmt::format("{} is read-only: nothing was written and its mode is kept; make it writable (chmod u+w {}) "
                          "and save again, or copy your changes elsewhere", doc.path(), doc.path());
        return false;
    }
    const fs::perms mode = exists ? fs::status(target, ec).permissions() : fs::perms::unknown;
    std::string text = writeDeck(*deck);
    if (exists) {
        fs::copy_file(target, target.string() + ".bak", fs::copy_options::overwrite_existing, ec);
        if (ec) {
            why = "cannot keep the previous version as .bak: " + ec.message() + "; nothing was written";
            return false;
        }
    }
    std::string failed = writeFileAtomic(target.string(), text);
    if (!failed.empty()) {
        why = failed + " (is the folder writable?); nothing was written";
        return false;
    }
    // The new file keeps the old one's permissions.
    if (mode != fs::perms::unknown) fs::permissions(target, mode, fs::perm_options::replace, ec);
    doc.markSaved(text);
    return true;
}

std::vector<std::string> problems(const Document& doc, int* errors) {
    Diagnostics d = doc.check();
    std::ostringstream os;
    d.print(os);
    std::vector<std::string> v;
    std::istringstream in(os.str());
    for (std::string l; std::getline(in, l);) v.push_back(l);
    if (errors) *errors = d.errorCount();
    return v;
}

std::vector<ProblemEntry> problemEntries(const Document& doc, int* errors, int* warnings) {
    Diagnostics d = doc.check();
    Diagnostics ignored;
    DeckPtr deck = doc.deck(ignored);
    std::vector<ProblemEntry> out;
    for (const Diagnostic& g : d.all()) {
        ProblemEntry p{g.format()};
        for (size_t i = 0; i < deck->cards.size(); ++i) {
            const Card& c = deck->cards[i];
            if (c.loc.file == g.loc.file && g.loc.line >= c.loc.line && g.loc.line < c.loc.line + c.lineCount) {
                p.card = static_cast<int>(i) + 1;
                p.readOnly = c.file != 0;
                break;
            }
        }
        out.push_back(p);
    }
    if (errors) *errors = d.errorCount();
    if (warnings) *warnings = d.warningCount();
    return out;
}

std::string nothingToRefer(const CardInfo& card, const Document& doc) {
    const FieldInfo* f = fieldInfo(card, 0);
    if (card.isText || !f || f->kind != Kind::Ref || !f->required()) return "";
    Context ctx{doc.spec()};
    if (ctx.list(f->ref, 0) != "none") return "";
    return fmt::format("a {} card names {} ({}), and the model has none yet: add that first", card.name, f->meaning, f->name);
}

int Session::openCheck() {
    int errors = 0, warnings = 0;
    std::vector<ProblemEntry> p = problemEntries(doc_, &errors, &warnings);
    if (p.empty()) return 0;
    ui_.say(fmt::format("--- {} as opened: {} error(s), {} warning(s) ---", doc_.path(), errors, warnings));
    for (const ProblemEntry& e : p)
        ui_.say(e.card ? fmt::format("card {}{}: {}", e.card, e.readOnly ? " (read-only)" : "", e.text) : e.text);
    ui_.say("edit N corrects card N; check lists the problems again");
    return errors;
}

Outcome Session::guided() {
    Wizard(doc_, ui_).run();
    if (review()) return Outcome::Saved;
    return menu();
}

bool Session::review() {
    ui_.say("--- review ---");
    int errors = 0;
    std::vector<std::string> p = problems(doc_, &errors);
    for (const std::string& l : p) ui_.say(l);
    ui_.say(errors ? fmt::format("the model has {} error(s)", errors) : "the model is valid");
    if (!askYesNo(ui_, fmt::format("Save {}?", doc_.path()), errors == 0,
                  errors ? "the deck can be saved with errors and corrected later" : "")) return false;
    return save();
}

bool Session::save() {
    std::string why;
    if (changedOnDisk(doc_) &&
        !askYesNo(ui_, fmt::format("{} was changed on disk since treeset read it (by another program?): overwrite it? "
                                   "(the version on disk is kept as {}.bak)", doc_.path(), doc_.path()),
                  false, "no: nothing is written and your changes stay here (compare the file, then save again or "
                         "quit); yes: your version is saved, the one on disk kept as .bak")) {
        ui_.error(fmt::format("not saved: {} was changed on disk; your changes are kept in this session", doc_.path()));
        return false;
    }
    if (!saveDeck(doc_, why)) {
        ui_.error(fmt::format("cannot save {}: {}", doc_.path(), why));
        return false;
    }
    if (journal_) journal_->clear();
    saved_ = true;
    ui_.say(fmt::format("saved {}", doc_.path()));
    return true;
}

Outcome Session::menu() {
    for (;;) {
        Question q{"Command (list, add CARD, edit N, delete N, copy N, wizard [SECTION], check, run, save, quit)",
                   "list: the cards numbered; add BODY: a new card field by field; edit 3: card 3 field by field "
                   "(old values as defaults); delete 3; copy 3; wizard hinges: a section's guided questions; "
                   "check: validate; run: treetops on the model as it is; save; quit",
                   "list", {}, [](const std::string& a) -> std::string {
                       std::istringstream in(a);
                       std::string c;
                       in >> c;
                       c = upper(c);
                       for (const char* k : {"LIST", "ADD", "EDIT", "DELETE", "COPY", "WIZARD", "CHECK", "RUN", "SAVE", "QUIT"})
                           if (c == k) return "";
                       return fmt::format("unknown command \"{}\"", a);
                   }};
        if (!command(ask(ui_, q))) return saved_ && !doc_.modified() ? Outcome::Saved : Outcome::Quit;
    }
}

namespace {
volatile std::sig_atomic_t interrupted = 0;
extern "C" void onInterrupt(int) { interrupted = 1; }
}  // namespace

// Plain mode's run: treetops on the model as it is, waited for, with a
// progress line every two seconds, then the result. Ctrl-C (SIGINT) cancels
// the run, not the session.
void Session::runAndWait() {
    Run run;
    std::string why;
    if (!run.start(doc_, treetopsNextToMe(), why)) {
        ui_.error(why);
        return;
    }
    ui_.say(fmt::format("running treetops on a copy of {} ... (Ctrl-C cancels it)", doc_.path()));
    struct sigaction sa{}, old{};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    interrupted = 0;
    ::sigaction(SIGINT, &sa, &old);
    auto next = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (run.running()) {
        if (interrupted) run.cancel();
        run.poll();
        if (!run.running()) break;
        if (std::chrono::steady_clock::now() >= next) {
            ui_.say("  " + run.progress());
            next += std::chrono::seconds(2);
        }
        ::usleep(20000);
    }
    ::sigaction(SIGINT, &old, nullptr);
    for (const std::string& l : run.report()) ui_.say(l);
}

void Session::list() {
    int n = 0;
    for (const CardEntry& e : doc_.listing())
        ui_.say(fmt::format("{:>4}{} {}", ++n, e.readOnly ? " (read-only, " + e.file + ")" : "", e.summary));
}

// Listing number `arg` is a card of an INCLUDEd file.
bool Session::isIncluded(const std::string& arg) const {
    std::optional<int> n = parseInteger(arg);
    std::vector<CardEntry> l = doc_.listing();
    return n && *n >= 1 && *n <= static_cast<int>(l.size()) && l[*n - 1].readOnly;
}

// The item index of listing number `arg`, -1 (and a message) when none.
int Session::itemOf(const std::string& arg, bool forEdit) {
    std::optional<int> n = parseInteger(arg);
    std::vector<CardEntry> l = doc_.listing();
    if (!n || *n < 1 || *n > static_cast<int>(l.size())) {
        ui_.error(fmt::format("no card {} (list shows 1 to {})", arg, l.size()));
        return -1;
    }
    const CardEntry& e = l[*n - 1];
    if (e.readOnly && forEdit) {
        ui_.error(fmt::format("card {} is in the included file {}: read-only", *n, e.file));
        return -1;
    }
    return e.item;
}

bool Session::command(const std::string& line) {
    std::istringstream in(line);
    std::string cmd, arg;
    in >> cmd >> arg;
    cmd = upper(cmd);
    Wizard w(doc_, ui_);
    if (cmd == "LIST") list();
    else if (cmd == "CHECK") {
        int errors = 0;
        for (const std::string& l : problems(doc_, &errors)) ui_.say(l);
        ui_.say(errors ? fmt::format("the model has {} error(s)", errors) : "the model is valid");
    } else if (cmd == "ADD") {
        doc_.beginUnit();
        const CardInfo* info = cardInfo(upper(arg));
        std::string missing = info ? nothingToRefer(*info, doc_) : "";
        if (!info) {
            std::vector<std::string> names;
            for (const CardInfo& c : catalogue()) names.push_back(c.name);
            ui_.error(fmt::format("no card \"{}\"{}", arg, didYouMean(arg, names)));
        } else if (!missing.empty()) {
            ui_.error(missing);   // its first question would have no answer
        } else {
            doc_.add(w.askCard(upper(arg)));
        }
        w.checkUnit();
    } else if (cmd == "COPY" && isIncluded(arg)) {
        // a card of an INCLUDEd file: a copy of it in the deck, to edit there
        doc_.beginUnit();
        const int n = *parseInteger(arg);
        const std::string file = doc_.listing()[n - 1].file;
        doc_.copyIntoDeck(n - 1);
        ui_.say(fmt::format("card {} copied from {} into the deck; while the INCLUDE stays, its key is given twice: "
                            "change the copy's key, or remove the INCLUDE and copy the rest", n, file));
        w.checkUnit();
    } else if (cmd == "EDIT" || cmd == "DELETE" || cmd == "COPY") {
        int i = itemOf(arg, true);
        if (i < 0) return true;
        doc_.beginUnit();
        if (cmd == "DELETE") doc_.erase(i);
        else if (cmd == "COPY") doc_.copy(i);
        else if (!cardInfo(doc_.items()[i].name)) ui_.error("no questions for card " + doc_.items()[i].name);
        else {
            Item old = doc_.items()[i];
            bool flex = old.name == "BODY" && old.fields.size() > 1 && upper(old.fields[1]) == "FLEX";
            int body = flex ? parseInteger(old.fields[0]).value_or(-1) : -1;
            if (body > 0 && w.beamOfBody(body) &&
                askYesNo(ui_, fmt::format("BODY {} is a beam made by treeset or treeflx: change the beam data and compute "
                                          "its cards again?", body), true,
                         "yes: the beam questions again, the recorded data as defaults; the body's NODE, MODE, SHAPE "
                         "and GSTIFF cards are replaced by the new ones; no: edit the BODY card itself"))
                w.recomputeBeam(body);
            else doc_.replace(i, w.askCard(old.name, &old, i));
        }
        w.checkUnit();
    } else if (cmd == "RUN") {
        runAndWait();
    } else if (cmd == "WIZARD") {
        bool found = arg.empty();
        if (arg.empty()) w.run();
        for (Section s : sections())
            if (!arg.empty() && arg == sectionName(s)) { w.section(s); found = true; }
        if (!found) ui_.error(fmt::format("no section \"{}\"", arg));
    } else if (cmd == "SAVE") {
        review();
    } else if (cmd == "QUIT") {
        return doc_.modified() && !askYesNo(ui_, "Discard the unsaved changes?", false);
    }
    return true;
}

}  // namespace tt::setup
