#include "core/session.hpp"
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include "core/runner.hpp"
#include "core/wizard.hpp"
#include "deck/document.hpp"
#include "deck/format.hpp"

namespace fs = std::filesystem;

namespace tt::setup {

Journal::Journal(std::string deckPath) : path_(deckPath + ".journal"), deck_(std::move(deckPath)) {}

void Journal::append(const std::string& line) {
    std::ofstream out(path_, std::ios::app | std::ios::binary);
    out << line << '\n';
    out.flush();
}

void Journal::clear() {
    std::error_code ec;
    fs::remove(path_, ec);
}

std::vector<std::string> Journal::lines() const {
    std::ifstream in(path_, std::ios::binary);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

bool Journal::recoverable() const {
    std::error_code ec;
    if (!fs::exists(path_, ec) || fs::file_size(path_, ec) == 0) return false;
    if (!fs::exists(deck_, ec)) return true;
    return fs::last_write_time(path_, ec) >= fs::last_write_time(deck_, ec);
}

std::string JournalAsker::line(const Question& q) {
    std::string l = inner_.line(q);
    journal_.append(l);
    return l;
}

std::string ReplayAsker::line(const Question& q) {
    if (lines_.empty()) return inner_.line(q);
    std::string l = lines_.front();
    lines_.pop_front();
    inner_.say(fmt::format("{} [{}]: {}", q.prompt, q.display(), l));
    return l;
}

namespace {

bool writeFile(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    return static_cast<bool>(out);
}

}  // namespace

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
    std::string text = writeDeck(*deck);
    fs::path tmp = target.parent_path() / (".#" + target.filename().string() + "." + std::to_string(getpid()) + ".tmp");
    if (!writeFile(tmp, text)) {
        why = "cannot write " + tmp.string();
        fs::remove(tmp, ec);
        return false;
    }
    if (fs::exists(target, ec)) {
        fs::copy_file(target, target.string() + ".bak", fs::copy_options::overwrite_existing, ec);
        if (ec) {
            why = "cannot keep the previous version as .bak: " + ec.message();
            fs::remove(tmp, ec);
            return false;
        }
    }
    fs::rename(tmp, target, ec);
    if (ec) {
        why = ec.message();
        fs::remove(tmp, ec);
        return false;
    }
    doc.markSaved();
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
        if (!cardInfo(upper(arg))) ui_.error(fmt::format("no card \"{}\"", arg));
        else doc_.add(w.askCard(upper(arg)));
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
