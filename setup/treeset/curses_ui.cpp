// treeset's full-screen interface; see curses_ui.hpp. Screens: the question
// screen (every question of the core's wizard and editor), the section menu
// (the editor's command question), the check screen (the review's save
// question, and F4), and pagers for help, the model summary and the tail of a
// treetops run. Every screen is redrawn from scratch on each key, so a
// terminal resize (KEY_RESIZE) needs nothing but a redraw.
#include "treeset/curses_ui.hpp"
#include <algorithm>
#include <clocale>
#include <csignal>
#include <deque>
#include <utility>
#include <curses.h>
#include <fmt/format.h>
#include <memory>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>
#include "core/catalogue.hpp"
#include "core/document.hpp"
#include "core/question.hpp"
#include "core/runner.hpp"
#include "core/session.hpp"
#include "deck/document.hpp"
#include "util/format.hpp"
#include "model/names.hpp"
#include "model/validate.hpp"

namespace fs = std::filesystem;
using namespace tt::setup;

namespace {

constexpr int kMinW = 80, kMinH = 24;

// Thrown by a screen: Esc (one answer back) and a confirmed quit.
struct GoBack {};
struct QuitNow {};

enum class Action { None, Help, Save, Run, Check, Summary, Quit, Back };

// F-keys and their letter equivalents (plain letters in menus and lists,
// Alt+letter, i.e. Esc then the letter, on the question screen).
Action actionOfKey(int ch) {
    switch (ch) {
    case KEY_F(1): case '?': return Action::Help;
    case KEY_F(2): case 's': return Action::Save;
    case KEY_F(3): case 'r': return Action::Run;
    case KEY_F(4): case 'c': return Action::Check;
    case KEY_F(5): case 'v': return Action::Summary;
    case KEY_F(10): case 'q': return Action::Quit;
    default: return Action::None;
    }
}

std::vector<std::string> wrap(const std::string& text, int width) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string word, cur;
    while (in >> word) {
        while (static_cast<int>(word.size()) > width) {
            if (!cur.empty()) { out.push_back(cur); cur.clear(); }
            out.push_back(word.substr(0, width));
            word = word.substr(width);
        }
        if (cur.empty()) cur = word;
        else if (static_cast<int>(cur.size() + 1 + word.size()) <= width) cur += " " + word;
        else { out.push_back(cur); cur = word; }
    }
    if (!cur.empty() || out.empty()) out.push_back(cur);
    return out;
}

// One line wrapped to `width` keeping its layout: a line that fits is kept as
// it is (tables stay aligned); a longer one breaks at blanks, its
// continuation lines indented two more than the line itself.
std::vector<std::string> wrapLine(const std::string& line, int width) {
    if (width < 8 || static_cast<int>(line.size()) <= width) return {line};
    size_t lead = std::min(line.find_first_not_of(' '), line.size());
    std::string indent(std::min<size_t>(lead + 2, width / 2), ' ');
    std::vector<std::string> out;
    for (const std::string& l : wrap(line.substr(lead), width - static_cast<int>(indent.size())))
        out.push_back((out.empty() ? std::string(lead, ' ') : indent) + l);
    return out;
}

std::vector<std::string> wrapLines(const std::vector<std::string>& lines, int width) {
    std::vector<std::string> out;
    for (const std::string& l : lines) {
        std::vector<std::string> w = wrapLine(l, width);
        out.insert(out.end(), w.begin(), w.end());
    }
    return out;
}

// Shortens text to `width` by eliding its middle, so both ends stay readable.
std::string elideMiddle(const std::string& text, int width) {
    if (static_cast<int>(text.size()) <= width) return text;
    if (width < 5) return text.substr(0, std::max(0, width));
    int head = (width - 3) / 2, tail = width - 3 - head;
    return text.substr(0, head) + "..." + text.substr(text.size() - tail);
}

void put(int row, int col, const std::string& text, attr_t attr = A_NORMAL, int width = -1) {
    if (row < 0 || row >= LINES) return;
    if (width < 0) width = COLS - col;
    if (width <= 0) return;
    std::string t = text.size() > static_cast<size_t>(width) ? text.substr(0, width) : text;
    attron(attr);
    mvaddstr(row, col, t.c_str());
    attroff(attr);
}

void bar(int row, const std::string& text) {
    std::string t = text;
    t.resize(COLS, ' ');
    put(row, 0, t, A_REVERSE);
}

// The message shown instead of a screen when the terminal is too small.
bool tooSmall() {
    if (COLS >= kMinW && LINES >= kMinH) return false;
    erase();
    put(0, 0, "treeset needs a terminal of at least 80x24");
    put(1, 0, "(this one is " + std::to_string(COLS) + "x" + std::to_string(LINES) + "); enlarge it");
    refresh();
    return true;
}

// The treetops run started with F3 (core/runner.hpp): it goes on while the
// user works; every screen's key loop polls it (readKey) and the title bar
// shows how far it is.
std::unique_ptr<Run> gRun;
bool gResultSeen = true;     // the result of the last run has been shown
std::string gRunNotice;      // one message when a run ended in the background

// What readKey returns when no key came within the poll interval of a run:
// the screen redraws (no key of ncurses has this code).
constexpr int kTick = KEY_MAX + 1;

void pollRun() {
    if (!gRun || !gRun->running()) return;
    gRun->poll();
    if (!gRun->running()) {
        gResultSeen = false;
        gRunNotice = "treetops " + gRun->status() + "; F3 shows the result";
    }
}

int readKey() {
    for (;;) {
        bool running = gRun && gRun->running();
        timeout(running ? 250 : -1);
        int ch = getch();
        timeout(-1);
        if (running) pollRun();
        if (ch == ERR) {
            if (running) return kTick;
            continue;
        }
        // KEY_RESIZE: ncurses has already resized stdscr; the caller redraws.
        // Other keys while the terminal is too small would act on a screen not shown: dropped.
        if (ch != KEY_RESIZE && (COLS < kMinW || LINES < kMinH)) continue;
        return ch;
    }
}

// The run's state for the title bar: "run 42% 1.4s", "run: exit 0 (F3)".
std::string runBadge() {
    if (!gRun) return "";
    if (gRun->running()) {
        double f = gRun->fraction();
        return fmt::format("[treetops {}{:.0f}s] ", f >= 0 ? fmt::format("{:.1f}% ", f * 100) : "", gRun->elapsed());
    }
    if (!gResultSeen) return fmt::format("[treetops done: exit {}, F3] ", gRun->exitCode());
    return "";
}

// Rows: 0 title bar; 1..H-6 main area; H-5 message; H-4, H-3 help; H-2, H-1 keys.
int mainBottom() { return LINES - 6; }

struct Frame {
    std::string title, screen, help, keys1, keys2, message;
    bool messageIsError = false;
};

void drawFrame(const Frame& f) {
    erase();
    std::string right = runBadge() + f.screen + " ";
    std::string left = " treeset  " + f.title;
    // A long deck path loses its middle, not its end (the file name, [modified]).
    if (static_cast<int>(left.size() + right.size()) >= COLS)
        left = " treeset  " + elideMiddle(f.title, std::max(0, COLS - static_cast<int>(right.size()) - 12));
    std::string t = left;
    if (static_cast<int>(t.size() + right.size()) < COLS) t += std::string(COLS - t.size() - right.size(), ' ') + right;
    bar(0, t);
    if (!f.message.empty()) put(LINES - 5, 0, (f.messageIsError ? "! " : "") + f.message, f.messageIsError ? A_BOLD : A_NORMAL);
    else if (!gRunNotice.empty()) put(LINES - 5, 0, gRunNotice, A_BOLD);
    // Two rows of help; when there is more, the second says where the rest is.
    std::vector<std::string> h = wrap(f.help, COLS - 6);
    if (h.size() > 2) {
        const std::string more = " ... (F1: all)";
        std::string second = h[1];
        while (!second.empty() && static_cast<int>(second.size() + more.size()) > COLS - 6) {
            size_t cut = second.find_last_of(' ');
            second = cut == std::string::npos ? "" : second.substr(0, cut);
        }
        h.resize(2);
        h[1] = second + more;
    }
    for (int i = 0; !f.help.empty() && i < 2 && i < static_cast<int>(h.size()); ++i) put(LINES - 4 + i, 0, (i ? "      " : "Help: ") + h[i]);
    bar(LINES - 2, " " + f.keys1);
    bar(LINES - 1, " " + f.keys2);
}

// What may be chosen for a question: its keyword choices, or the list of what
// exists that the core puts in the help ("; choose from: 1 2", "existing: 1").
std::vector<std::string> choicesOf(const Question& q) {
    if (!q.choices.empty()) return q.choices;
    for (const char* tag : {"choose from: ", "existing: "}) {
        size_t p = q.help.find(tag);
        if (p == std::string::npos) continue;
        std::string rest = q.help.substr(p + std::string(tag).size());
        rest = rest.substr(0, rest.find(';'));
        std::istringstream in(rest);
        std::vector<std::string> v;
        for (std::string w; in >> w;)
            if (w != "none") v.push_back(w);
        return v;
    }
    return {};
}

bool startsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

// --- treetops on a copy of the model ---

const char* kKeysCommon = "F1/? help  F2/s save  F3/r run  F4/c check  F5/v summary  F10/q quit";

// A scrollable text in a pad (help, summary, run output, problems).
void pager(const std::string& title, const std::string& screen, const std::vector<std::string>& original, bool atEnd = false) {
    // Long lines wrap at the screen's width (rebuilt after a resize).
    std::vector<std::string> lines;
    WINDOW* pad = nullptr;
    int builtFor = -1, n = 1;
    size_t w = 1;
    int top = atEnd ? 1 << 30 : 0, left = 0;
    for (;;) {
        if (builtFor != COLS) {
            if (pad) delwin(pad);
            lines = wrapLines(original, std::max(20, COLS - 1));
            w = 1;
            for (const std::string& l : lines) w = std::max(w, l.size());
            n = std::max<int>(1, static_cast<int>(lines.size()));
            pad = newpad(n, static_cast<int>(w) + 1);
            for (int i = 0; i < static_cast<int>(lines.size()); ++i) mvwaddstr(pad, i, 0, lines[i].c_str());
            builtFor = COLS;
        }
        if (!tooSmall()) {
            int rows = LINES - 3;
            top = std::max(0, std::min(top, n - rows));
            Frame f{title, screen, "", "Up/Down PgUp/PgDn Home/End scroll  Left/Right sideways",
                    "Enter, Esc or q: back   (" + std::to_string(std::min(n, top + rows)) + "/" + std::to_string(n) + " lines)", ""};
            drawFrame(f);
            wnoutrefresh(stdscr);
            pnoutrefresh(pad, top, left, 1, 0, LINES - 3, COLS - 1);
            doupdate();
        }
        int ch = readKey();
        int page = std::max(1, LINES - 4);
        switch (ch) {
        case KEY_UP: case 'k': --top; break;
        case KEY_DOWN: case 'j': ++top; break;
        case KEY_PPAGE: top -= page; break;
        case KEY_NPAGE: case ' ': top += page; break;
        case KEY_HOME: top = 0; break;
        case KEY_END: top = n; break;
        case KEY_LEFT: left = std::max(0, left - 10); break;
        case KEY_RIGHT: left = std::min(static_cast<int>(w), left + 10); break;
        case 27: case 'q': case '\n': case KEY_ENTER: case KEY_F(10):
            delwin(pad);
            return;
        default: break;
        }
        top = std::max(0, top);
    }
}

// Asks y/n on the message line; true for yes.
bool confirm(const std::string& question) {
    for (;;) {
        if (!tooSmall()) {
            std::string t = question + " (y/n) ";
            t.resize(COLS, ' ');
            put(LINES - 5, 0, t, A_REVERSE);
            refresh();
        }
        int ch = readKey();
        if (ch == 'y' || ch == 'Y') return true;
        if (ch == 'n' || ch == 'N' || ch == 27) return false;
    }
}

class CursesAsker : public Asker {
public:
    // A new session on `doc` (after Esc: the answers so far, replayed quietly).
    void attach(Document& doc, bool guided, std::vector<std::string> replay = {}) {
        doc_ = &doc;
        guided_ = guided;
        log_.clear();
        message_.clear();
        section_.clear();
        replay_.assign(replay.begin(), replay.end());
    }
    bool quitRequested() const { return quit_; }
    std::string line(const Question& q) override {
        if (!replay_.empty()) {
            std::string a = replay_.front();
            replay_.pop_front();
            log_.push_back(q.prompt + " [" + q.display() + "]: " + a);
            return a;
        }
        if (startsWith(q.prompt, "Command (")) {
            if (!pending_.empty()) return std::exchange(pending_, "");
            return menuScreen();
        }
        if (startsWith(q.prompt, "Save ") && q.prompt.size() > 10 && q.prompt.substr(q.prompt.size() - 10) == "? (yes/no)")
            return saveScreen(q);
        return questionScreen(q);
    }
    void say(const std::string& t) override {
        log_.push_back(t);
        if (startsWith(t, "--- ") && t.size() > 8) {
            section_ = t.substr(4, t.size() - 8);
            return;
        }
        message_ = t;
        messageIsError_ = false;
    }
    void error(const std::string& t) override {
        log_.push_back("! " + t);
        message_ = t;
        messageIsError_ = true;
    }
    // A problem the validation found at the card just completed: in the log
    // above the next question and on the message line.
    void problem(const std::string& t) override {
        log_.push_back("! " + t);
        message_ = t;
        messageIsError_ = true;
    }

private:
    std::string title() const {
        return doc_->path() + (doc_->modified() ? "  [modified]" : "") + (guided_ ? "  (new model: guided setup)" : "");
    }

    // F-key actions shared by every screen; true when handled.
    bool common(Action a, bool inMenu) {
        switch (a) {
        case Action::Run:
            runScreen();
            return true;
        case Action::Summary: {
            std::ostringstream os;
            tt::ModelSpec spec = doc_->spec();
            tt::printSummary(spec, os);
            std::vector<std::string> v;
            std::istringstream in(os.str());
            for (std::string l; std::getline(in, l);) v.push_back(l);
            for (const std::string& l : tt::connectionLines(spec)) v.push_back(l);
            pager(title(), "summary", v);
            return true;
        }
        case Action::Check:
            if (!inMenu) checkScreen(false);
            return !inMenu;
        case Action::Quit:
            if (gRun && gRun->running() && !confirm("treetops is still running: stop it and quit?")) return true;
            if (!doc_->modified() || confirm("Quit without saving the changes?")) throw QuitNow{};
            return true;
        default: return false;
        }
    }

    // --- F3: treetops on the model, in the background ---
    // Starts a run (or comes back to the one going, or to a result not yet
    // seen) and shows its progress; c cancels it, Esc leaves it running.
    void runScreen() {
        if (!gRun || (!gRun->running() && gResultSeen)) {
            auto run = std::make_unique<Run>();
            std::string why;
            if (!run->start(*doc_, treetopsNextToMe(), why)) {
                message_ = "cannot run treetops: " + why;
                messageIsError_ = true;
                return;
            }
            gRun = std::move(run);
            gRunNotice.clear();
        }
        std::string note;
        while (gRun->running()) {
            if (!tooSmall()) {
                Frame f{title(), "run", "treetops runs on a copy of the model; the other screens work meanwhile",
                        "c cancel the run   Esc/b back to the model (the run goes on)   F1/? help",
                        "F3 comes back here; meanwhile the title bar shows how far the run is", note, !note.empty()};
                drawFrame(f);
                std::vector<std::string> v{
                    "Running treetops on a copy of " + doc_->path() + (doc_->modified() ? " (the model as edited, not saved)" : ""),
                    "", fmt::format("  elapsed     {:.1f} s", gRun->elapsed())};
                double fr = gRun->fraction();
                if (fr >= 0 && gRun->tf() > gRun->t0()) {
                    v.push_back(fmt::format("  simulated   t = {:.6g} s of {:.6g} to {:.6g} s", gRun->t0() + fr * (gRun->tf() - gRun->t0()),
                                            gRun->t0(), gRun->tf()));
                    // As wide as the screen allows; treetops reports every 0.1 % (and between print times).
                    int w = std::max(20, COLS - 14), filled = std::min(w, static_cast<int>(fr * w));
                    v.push_back("  [" + std::string(filled, '#') + std::string(w - filled, '.') + fmt::format("] {:.1f}%", fr * 100));
                } else {
                    v.push_back("  simulated   (treetops is reading and checking the deck)");
                }
                if (gRun->cancelled()) v.push_back("  cancelling ...");
                const std::vector<std::string>& m = gRun->messages();
                if (!m.empty()) {
                    v.push_back("");
                    v.push_back("Messages so far:");
                    int room = mainBottom() - 1 - static_cast<int>(v.size());
                    for (size_t i = m.size() > static_cast<size_t>(std::max(room, 0)) ? m.size() - std::max(room, 0) : 0; i < m.size(); ++i)
                        v.push_back("  " + m[i]);
                }
                for (int i = 0; i < static_cast<int>(v.size()) && 1 + i <= mainBottom(); ++i) put(1 + i, 0, v[i], i == 0 ? A_BOLD : A_NORMAL);
                curs_set(0);
                refresh();
            }
            int ch = readKey();
            if (ch == kTick) continue;
            note.clear();
            switch (ch) {
            case 'c': case 'C': gRun->cancel(); break;
            case 27: case 'b': case 'q': case KEY_F(10): return;
            case KEY_F(1): case '?':
                pager(title(), "help", {
                    "treetops runs on a copy of the model (the deck as it is now, saved or not), in the",
                    "deck's folder; its output files are the deck's own: for first.dat, first.out",
                    "(listing), first.csv (time histories), with LINEAR also first.lin and first.m.",
                    "",
                    "  c          cancel the run (nothing is written by a cancelled run)",
                    "  Esc or b   back to the model: the run goes on, the title bar shows how far it is;",
                    "             F3 comes back here, and shows the result when it has ended",
                    "",
                    "The result screen gives the exit status, the first error lines, where the output",
                    "files are and the tail of the listing."});
                break;
            default: note = "c cancels the run, Esc goes back to the model (the run goes on)"; break;
            }
        }
        resultScreen();
    }

    void resultScreen() {
        gResultSeen = true;
        gRunNotice.clear();
        std::vector<std::string> v = gRun->report();
        for (const std::string& o : gRun->outputs()) {
            if (o.size() < 4 || o.substr(o.size() - 4) != ".out") continue;
            v.push_back("");
            v.push_back("--- tail of the listing (" + o + ") ---");
            std::vector<std::string> t = listingTail(o, 200);
            v.insert(v.end(), t.begin(), t.end());
        }
        std::string status = gRun->cancelled() ? "treetops cancelled" : "treetops exit " + std::to_string(gRun->exitCode());
        pager(title(), status, v, true);
    }

    // --- the question screen ---
    std::string questionScreen(const Question& q) {
        std::vector<std::string> choices = choicesOf(q);
        std::string text;
        size_t cur = 0;
        int sel = -1;
        std::string note;
        for (;;) {
            std::string answer = trim(text);
            std::string why = q.check ? q.check(answer.empty() ? q.dflt : answer) : "";
            if (!tooSmall()) drawQuestion(q, choices, text, cur, sel, why, note);
            int ch = readKey();
            if (ch == kTick) continue;
            note.clear();
            Action a = Action::None;
            if (ch == 27) {
                nodelay(stdscr, TRUE);
                int next = getch();
                nodelay(stdscr, FALSE);
                if (next == ERR) throw GoBack{};
                a = actionOfKey(next);
            } else if (ch >= KEY_F(1) && ch <= KEY_F(12)) {
                a = actionOfKey(ch);
            } else if (ch == '?' && text.empty()) {
                a = Action::Help;
            }
            if (a != Action::None) {
                if (a == Action::Help) helpScreen(q, choices);
                else if (a == Action::Save)
                    note = guided_ ? "the deck is saved after the last question of the guided setup"
                                   : "finish this card first (Enter on each field); then F2 in the menu saves";
                else common(a, false);
                continue;
            }
            switch (ch) {
            case '\n': case '\r': case KEY_ENTER:
                if (!why.empty()) { beep(); note = why; break; }
                log_.push_back(q.prompt + " [" + q.display() + "]: " + answer);
                message_.clear();
                return answer;
            case KEY_BACKSPACE: case 127: case 8:
                if (cur > 0) { text.erase(cur - 1, 1); --cur; }
                break;
            case KEY_DC: if (cur < text.size()) text.erase(cur, 1); break;
            case KEY_LEFT: if (cur > 0) --cur; break;
            case KEY_RIGHT: if (cur < text.size()) ++cur; break;
            case KEY_HOME: case 1: cur = 0; break;
            case KEY_END: case 5: cur = text.size(); break;
            case 21: text.clear(); cur = 0; break;   // Ctrl-U
            case '\t':
                text = q.display();
                cur = text.size();
                break;
            case KEY_UP: case KEY_DOWN:
                if (choices.empty()) { note = "no list for this question: type the answer"; break; }
                sel = ch == KEY_DOWN ? (sel + 1) % static_cast<int>(choices.size())
                                     : (sel <= 0 ? static_cast<int>(choices.size()) - 1 : sel - 1);
                text = choices[sel];
                cur = text.size();
                break;
            case KEY_RESIZE: break;
            default:
                if (ch >= 32 && ch < 256 && ch != 127) {
                    text.insert(cur, 1, static_cast<char>(ch));
                    ++cur;
                }
            }
        }
    }

    void drawQuestion(const Question& q, const std::vector<std::string>& choices, const std::string& text, size_t cur,
                      int sel, const std::string& why, const std::string& note) {
        Frame f{title(), guided_ ? "guided setup" + (section_.empty() ? "" : ": " + section_) : "edit card", q.help.empty() ? q.prompt : q.help,
                "F1/? help  F2 save  F3 run  F4 check  F5 summary  F10 quit  (Esc+s/r/c/v/q)",
                "Enter accept  Esc back  Up/Down choose from the list  Tab edit default",
                message_, messageIsError_};
        drawFrame(f);
        int width = COLS - 2;
        std::vector<std::string> block;
        std::vector<attr_t> attrs;
        for (const std::string& l : wrap(q.prompt, width)) { block.push_back(l); attrs.push_back(A_BOLD); }
        block.push_back("");
        attrs.push_back(A_NORMAL);
        int fieldRow = static_cast<int>(block.size());
        block.push_back("");   // the field, drawn below
        attrs.push_back(A_NORMAL);
        std::string warn = why.empty() && note.empty() && q.warn ? q.warn(trim(text).empty() ? q.dflt : trim(text)) : "";
        std::string status = !note.empty() ? "  ! " + note
                           : why.empty() ? (text.empty() ? "  Enter takes the default: " + (q.display().empty() ? "(blank)" : q.display()) : "  ok")
                                         : "  ! " + why;
        if (!warn.empty()) status += (text.empty() ? "; warning: " : " (warning: ") + warn + (text.empty() ? "" : ")");
        // A long message wraps (at most three lines), indented under its start.
        std::vector<std::string> st = wrap(status, width - 4);
        for (size_t i = 0; i < st.size() && i < 3; ++i) {
            block.push_back(i ? "    " + st[i] : "  " + st[i]);
            attrs.push_back(why.empty() && note.empty() && warn.empty() ? A_NORMAL : A_BOLD);
        }
        std::vector<std::string> chLines;
        if (!choices.empty()) {
            block.push_back("");
            attrs.push_back(A_NORMAL);
            block.push_back("Choose (Up/Down):");
            attrs.push_back(A_NORMAL);
        }
        int top = 1, bottom = mainBottom();
        // Choice rows: the items laid out left to right.
        std::vector<std::vector<std::pair<int, int>>> rows;   // (choice index, column)
        if (!choices.empty()) {
            rows.emplace_back();
            int col = 2;
            for (int i = 0; i < static_cast<int>(choices.size()); ++i) {
                int w = static_cast<int>(choices[i].size()) + 2;
                if (col + w > COLS - 1 && !rows.back().empty()) { rows.emplace_back(); col = 2; }
                rows.back().push_back({i, col});
                col += w + 1;
            }
        }
        // What the chosen (or typed) choice means, under the choices.
        std::string meaning;
        for (size_t i = 0; i < q.choices.size() && meaning.empty(); ++i)
            if (static_cast<int>(i) == sel || (sel < 0 && upper(trim(text)) == upper(q.choices[i]))) meaning = choiceLine(q, i);
        std::vector<std::string> meaningLines = meaning.empty() ? std::vector<std::string>{} : wrap(meaning, width - 2);
        if (meaningLines.size() > 2) meaningLines.resize(2);
        int need = static_cast<int>(block.size() + rows.size() + meaningLines.size());
        int start = std::max(top, bottom - need + 1);
        int logRows = start - top - 1;
        // The answers so far, long ones wrapped; as many of the latest as fit.
        std::vector<std::string> history;
        for (size_t i = log_.size(); i-- > 0 && static_cast<int>(history.size()) < logRows;) {
            std::vector<std::string> w = wrapLine(log_[i], COLS - 1);
            history.insert(history.begin(), w.begin(), w.end());
        }
        int skip = std::max(0, static_cast<int>(history.size()) - logRows);
        for (int i = skip, r = top; i < static_cast<int>(history.size()) && r < start - 1; ++i, ++r) put(r, 0, history[i]);
        for (int i = 0; i < static_cast<int>(block.size()) && start + i <= bottom; ++i) put(start + i, 0, block[i], attrs[i]);
        int cr = start + static_cast<int>(block.size());
        for (const auto& row : rows) {
            if (cr > bottom) break;
            for (auto [i, col] : row) put(cr, col, (i == sel ? "[" : " ") + choices[i] + (i == sel ? "]" : " "), i == sel ? A_REVERSE : A_NORMAL);
            ++cr;
        }
        for (const std::string& l : meaningLines)
            if (cr <= bottom) put(cr++, 2, l);
        // The field: "> " then the text in an underlined box.
        int fr = start + fieldRow;
        int boxW = COLS - 4;
        size_t off = cur > static_cast<size_t>(boxW - 1) ? cur - boxW + 1 : 0;
        std::string shown = text.substr(std::min(off, text.size()));
        shown.resize(boxW, ' ');
        put(fr, 0, "> ");
        put(fr, 2, shown, A_UNDERLINE);
        curs_set(1);
        move(fr, 2 + static_cast<int>(cur - off));
        refresh();
    }

    void helpScreen(const Question& q, const std::vector<std::string>& choices) {
        std::vector<std::string> v;
        for (const std::string& l : wrap(q.prompt, 76)) v.push_back(l);
        v.push_back("");
        for (const std::string& l : wrap(q.help.empty() ? "no help for this question" : q.help, 76)) v.push_back("  " + l);
        v.push_back("");
        v.push_back("  default (Enter on an empty field): " + (q.display().empty() ? std::string("(blank)") : q.display()));
        if (!choices.empty()) {
            std::string all;
            for (const std::string& c : choices) all += c + " ";
            v.push_back("  choices: " + all);
        }
        v.insert(v.end(), {"", "Keys on the question screen:",
                           "  Enter        accept the answer (checked as you type; refused when wrong)",
                           "  Esc          back: take back the previous answer and ask it again",
                           "  Up/Down      step through the list of choices (what exists in the model)",
                           "  Tab          put the default in the field to edit it",
                           "  Ctrl-U       clear the field; Left/Right/Home/End/Backspace edit",
                           "  F1 or ?      this help (? on an empty field)",
                           "  F2           save (at the end of the guided setup, or in the menu)",
                           "  F3           run treetops on the model (in the background; progress, cancel, result)",
                           "  F4           check the whole model now",
                           "  F5           summary: the tree, NS and what is connected to what",
                           "  F10          quit (asks first when there are unsaved changes)",
                           "  Esc then a letter (s r c v q) does the same as F2 F3 F4 F5 F10."});
        pager(title(), "help", v);
    }

public:
    // An existing deck just opened: its problems (the simulation's checks), when
    // it has any, on the check screen; Enter on one edits its card.
    void openReview() {
        int errors = 0, warnings = 0;
        if (problemEntries(*doc_, &errors, &warnings).empty()) return;
        checkScreen(false, true);
    }

private:
    // --- the check screen ---
    // forSave: Enter/F2/s saves; opened: the problems of a deck just opened.
    // Returns 1 save, 0 back, 2 jump (pending_ set).
    int checkScreen(bool forSave, bool opened = false) {
        int errors = 0, warnings = 0;
        std::vector<ProblemEntry> p = problemEntries(*doc_, &errors, &warnings);
        int sel = 0, top = 0;
        std::string note;
        for (;;) {
            if (!tooSmall()) {
                std::string head = errors ? std::to_string(errors) + " error(s), " + std::to_string(warnings) + " warning(s)"
                                 : warnings ? "the model is valid (" + std::to_string(warnings) + " warning(s))"
                                            : "the model is valid";
                Frame f{title(), forSave ? "save" : opened ? "opened" : "check",
                        p.empty() ? "nothing to correct" : "Enter on a problem: edit the card it points at",
                        forSave ? "F2/s save now  Enter edit the card  Esc/q back (not saved)  F1/? help"
                                : opened ? "Enter edit the card  Esc/q on to the menu  F1/? help"
                                         : "Enter edit the card  Esc/q back  F1/? help",
                        "Up/Down PgUp/PgDn move", note, !note.empty()};
                drawFrame(f);
                std::string heading = forSave ? "Save " + doc_->path() + "?  " + head
                                    : opened ? "Opened " + doc_->path() + ": " + head + " (the checks treetops makes)"
                                             : "Check: " + head;
                int r = 1;
                for (const std::string& l : wrapLine(heading, COLS - 1)) put(r++, 0, l, A_BOLD);
                if (forSave && errors) put(r++, 0, "the deck can be saved with errors and corrected later");
                // Each problem wraps onto as many rows as it needs; the selected one stays in view.
                int r0 = r + 1, rows = std::max(1, mainBottom() - r0 + 1);
                std::vector<std::vector<std::string>> text(p.size());
                for (size_t i = 0; i < p.size(); ++i)
                    text[i] = wrapLine((p[i].card ? "card " + std::to_string(p[i].card) + ": " : "") + p[i].text, COLS - 3);
                if (sel < top) top = sel;
                auto height = [&](int from, int to) {
                    int h = 0;
                    for (int i = from; i <= to; ++i) h += static_cast<int>(text[i].size());
                    return h;
                };
                while (top < sel && height(top, sel) > rows) ++top;
                for (int i = top, row = r0; i < static_cast<int>(p.size()) && row < r0 + rows; ++i)
                    for (size_t k = 0; k < text[i].size() && row < r0 + rows; ++k, ++row)
                        put(row, 0, (i == sel && k == 0 ? "> " : "  ") + text[i][k], i == sel ? A_REVERSE : A_NORMAL, COLS);
                if (p.empty()) put(r0, 2, "no problems");
                refresh();
            }
            int ch = readKey();
            if (ch == kTick) continue;
            note.clear();
            int n = static_cast<int>(p.size());
            switch (ch) {
            case KEY_UP: sel = std::max(0, sel - 1); break;
            case KEY_DOWN: sel = std::min(std::max(0, n - 1), sel + 1); break;
            case KEY_PPAGE: sel = std::max(0, sel - 10); break;
            case KEY_NPAGE: sel = std::min(std::max(0, n - 1), sel + 10); break;
            case KEY_F(2): case 's': if (forSave) return 1; break;
            case '\n': case '\r': case KEY_ENTER:
                if (n == 0) { if (forSave) return 1; return 0; }
                if (!p[sel].card) { note = "this problem points at no card"; break; }
                if (p[sel].readOnly) { note = "that card is in an included file: read-only"; break; }
                pending_ = "edit " + std::to_string(p[sel].card);
                return 2;
            case KEY_F(1): case '?': {
                std::vector<std::string> all;
                for (const ProblemEntry& x : p) all.push_back(x.text);
                pager(title(), "problems", all);
                break;
            }
            case 27: case 'q': case KEY_F(10): return 0;
            default: break;
            }
        }
    }

    std::string saveScreen(const Question&) {
        int r = checkScreen(true);
        std::string a = r == 1 ? "yes" : "no";
        log_.push_back("Save " + doc_->path() + "? " + a);
        return a;
    }

    // --- the section menu (the editor's command question) ---
    struct Row {
        int section = -1;   // heading of this section, or -1
        int card = 0;       // listing number of a card row
        bool readOnly = false;
        std::string text;
    };

    std::vector<Row> menuRows() const {
        std::vector<CardEntry> l = doc_->listing();
        std::vector<Row> rows;
        auto sectionOf = [](const std::string& name) {
            const CardInfo* c = cardInfo(name);
            return c ? static_cast<int>(c->section) : static_cast<int>(Section::Title);
        };
        for (Section s : sections()) {
            int si = static_cast<int>(s);
            std::string name = sectionName(s);
            int count = 0;
            for (const CardEntry& e : l) count += sectionOf(e.name) == si;
            rows.push_back({si, 0, false, name + (count ? " (" + std::to_string(count) + ")" : "")});
            for (size_t i = 0; i < l.size(); ++i) {
                if (sectionOf(l[i].name) != si) continue;
                char num[32];
                std::snprintf(num, sizeof num, "%4zu ", i + 1);
                rows.push_back({-1, static_cast<int>(i) + 1, l[i].readOnly,
                                std::string(num) + (l[i].readOnly ? "[read-only] " : "") + l[i].summary +
                                    (l[i].readOnly ? "   (" + l[i].file + ")" : "")});
            }
        }
        return rows;
    }

    // The section of a row: its heading above it.
    static int sectionAt(const std::vector<Row>& rows, int i) {
        for (; i >= 0; --i)
            if (rows[i].section >= 0) return rows[i].section;
        return 0;
    }

    std::string menuScreen() {
        quit_ = false;
        guided_ = false;   // the guided setup is over (or this deck existed)
        std::string note;
        int top = 0;
        for (;;) {
            std::vector<Row> rows = menuRows();
            int n = static_cast<int>(rows.size());
            menuSel_ = std::max(0, std::min(menuSel_, n - 1));
            if (!tooSmall()) {
                const Row& r = rows[menuSel_];
                std::string help = r.section >= 0
                    ? std::string("section ") + sectionName(static_cast<Section>(r.section)) +
                          ": Enter or w asks the section's guided questions; a adds one card"
                    : r.readOnly ? "from an included file: read-only (y copies it into the deck)"
                                 : "card " + std::to_string(r.card) + ": Enter/e edits it field by field (old values as defaults)";
                const CardInfo* info = r.card ? cardInfo(doc_->listing()[r.card - 1].name) : nullptr;
                if (info) help = std::string(info->name) + ": " + info->meaning + ". " + help;
                Frame f{title(), "menu", help, kKeysCommon,
                        "Enter/e edit  a add  d delete  y copy  w section wizard  Up/Down PgUp/PgDn move",
                        note.empty() ? message_ : note, note.empty() ? messageIsError_ : true};
                drawFrame(f);
                int r0 = 1, h = mainBottom() - r0 + 1;
                if (menuSel_ < top) top = menuSel_;
                if (menuSel_ >= top + h) top = menuSel_ - h + 1;
                for (int i = top; i < n && i < top + h; ++i) {
                    const Row& x = rows[i];
                    std::string t = (i == menuSel_ ? "> " : "  ") + (x.section >= 0 ? "[" + x.text + "]" : "  " + x.text);
                    attr_t at = (i == menuSel_ ? A_REVERSE : A_NORMAL) | (x.section >= 0 ? A_BOLD : A_NORMAL);
                    if (i == menuSel_) t.resize(COLS, ' ');
                    put(r0 + i - top, 0, t, at);
                }
                curs_set(0);
                refresh();
            }
            int ch = readKey();
            if (ch == kTick) continue;
            note.clear();
            message_.clear();
            const Row& r = rows[menuSel_];
            std::string sec = sectionName(static_cast<Section>(sectionAt(rows, menuSel_)));
            switch (ch) {
            case KEY_UP: case 'k': --menuSel_; continue;
            case KEY_DOWN: case 'j': ++menuSel_; continue;
            case KEY_PPAGE: menuSel_ -= 10; continue;
            case KEY_NPAGE: menuSel_ += 10; continue;
            case KEY_HOME: menuSel_ = 0; continue;
            case KEY_END: menuSel_ = n - 1; continue;
            case '\n': case '\r': case KEY_ENTER: case 'e':
                if (r.section >= 0) return "wizard " + sec;
                if (r.readOnly) { note = "card " + std::to_string(r.card) + " is in an included file: read-only"; continue; }
                return "edit " + std::to_string(r.card);
            case 'w': return "wizard " + sec;
            case 'a': case KEY_IC: {
                std::string card = chooseCard(sectionAt(rows, menuSel_));
                if (!card.empty()) return "add " + card;
                continue;
            }
            case 'd': case KEY_DC:
                if (!r.card) { note = "choose a card to delete"; continue; }
                if (r.readOnly) { note = "read-only: the card is in an included file"; continue; }
                if (confirm("Delete card " + std::to_string(r.card) + "?")) return "delete " + std::to_string(r.card);
                continue;
            case 'y':
                // an included card is copied into the deck, where it can be edited
                if (!r.card) { note = "choose a card to copy"; continue; }
                return "copy " + std::to_string(r.card);
            case 27: note = "Esc: nothing to go back to here; F10/q quits"; continue;
            case KEY_F(1): case '?': menuHelp(); continue;
            default: break;
            }
            Action a = actionOfKey(ch);
            if (a == Action::Save) return "save";
            if (a == Action::Check) {
                if (checkScreen(false) == 2) return std::exchange(pending_, "");
                continue;
            }
            if (a == Action::Quit) {
                if (gRun && gRun->running() && !confirm("treetops is still running: stop it and quit?")) continue;
                quit_ = true;
                return "quit";
            }
            common(a, true);
        }
    }

    void menuHelp() {
        pager(title(), "help", {
            "The menu lists the sections of the model in the order of the guided setup,",
            "each with its cards (numbered in deck order; comments and order are kept).",
            "",
            "  Up/Down, PgUp/PgDn, Home/End   move",
            "  Enter or e    on a card: edit it field by field (old values as defaults)",
            "                on a section: ask the section's guided questions",
            "  a or Insert   add a card (choose its kind from a list)",
            "  d or Delete   delete the card (asks first)",
            "  y             copy the card (the copy follows the original)",
            "  w             the guided questions of the section",
            "  F2 or s       check the model, then save (atomic, previous version kept as .bak)",
            "  F3 or r       run treetops on the model in the background: progress, cancel,",
            "                then the result (exit status, errors, output files, the listing)",
            "  F4 or c       check: every problem; Enter on one edits its card",
            "  F5 or v       summary: the tree, NS and what is connected to what",
            "  F10 or q      quit (asks first when there are unsaved changes)",
            "  F1 or ?       this help",
            "",
            "Cards read from INCLUDEd files are marked [read-only].",
            "While editing a card, Esc takes back the last answer (at the first field: back here).",
        });
    }

    // A list of every kind of card, grouped by section; "" when cancelled.
    std::string chooseCard(int section) {
        std::vector<std::string> rowsText;
        std::vector<std::string> names;
        int sel = -1;
        for (Section s : sections()) {
            rowsText.push_back(std::string("[") + sectionName(s) + "]");
            names.push_back("");
            for (const CardInfo& c : catalogue()) {
                if (c.section != s) continue;
                if (sel < 0 && static_cast<int>(s) == section) sel = static_cast<int>(names.size());
                char buf[200];
                std::snprintf(buf, sizeof buf, "  %-8s %s", c.name, c.meaning);
                rowsText.push_back(buf);
                names.push_back(c.name);
            }
        }
        if (sel < 0) sel = 1;
        int top = 0, n = static_cast<int>(names.size());
        for (;;) {
            if (!tooSmall()) {
                Frame f{title(), "add card", "choose the kind of card to add; its fields are asked one by one",
                        "Enter add  Esc/q back  F1/? help", "Up/Down PgUp/PgDn move", ""};
                drawFrame(f);
                int h = mainBottom();
                if (sel < top) top = sel;
                if (sel >= top + h) top = sel - h + 1;
                for (int i = top; i < n && i < top + h; ++i) {
                    std::string t = (i == sel ? "> " : "  ") + rowsText[i];
                    if (i == sel) t.resize(COLS, ' ');
                    put(1 + i - top, 0, t, (i == sel ? A_REVERSE : A_NORMAL) | (names[i].empty() ? A_BOLD : A_NORMAL));
                }
                refresh();
            }
            int ch = readKey();
            int step = 0;
            switch (ch) {
            case KEY_UP: step = -1; break;
            case KEY_DOWN: step = 1; break;
            case KEY_PPAGE: step = -10; break;
            case KEY_NPAGE: step = 10; break;
            case '\n': case '\r': case KEY_ENTER: return names[sel];
            case 27: case 'q': return "";
            case KEY_F(1): case '?':
                pager(title(), "help", {"Choose the kind of card with Up/Down and press Enter;",
                                        "the card's fields are then asked one by one, each with its help line.",
                                        "Esc or q goes back to the menu."});
                break;
            default: break;
            }
            if (step) {
                sel = std::max(0, std::min(n - 1, sel + step));
                while (names[sel].empty() && sel + (step > 0 ? 1 : -1) >= 0 && sel + (step > 0 ? 1 : -1) < n)
                    sel += step > 0 ? 1 : -1;
                if (names[sel].empty()) sel = std::min(n - 1, sel + 1);
            }
        }
    }

    Document* doc_ = nullptr;
    bool guided_ = false;
    std::vector<std::string> log_;
    std::deque<std::string> replay_;
    std::string section_;
    std::string message_;
    bool messageIsError_ = false;
    std::string pending_;
    int menuSel_ = 0;
    bool quit_ = false;
};

struct Screen {
    Screen() {
        std::setlocale(LC_ALL, "");
        set_escdelay(60);
        initscr();
        cbreak();
        noecho();
        nonl();
        keypad(stdscr, TRUE);
        setCrashCleanup([] { endwin(); });   // best effort: the terminal back before the crash message
    }
    ~Screen() {
        setCrashCleanup(nullptr);
        endwin();
    }
};

}  // namespace

int cursesMode(const std::string& path, RecoverMode mode) {
    {
        std::error_code ec;
        if (fs::exists(path, ec)) {
            Document probe(path);
            tt::Diagnostics diags;
            if (!probe.load(diags)) {
                diags.print(std::cerr);
                std::cerr << "treeset: error: cannot edit " << path << "\n";
                return 2;
            }
        }
    }
    removeStaleRunCopies(path);
    Journal journal(path);
    // A run still going when treeset ends is stopped (and its copy removed).
    struct StopRun { ~StopRun() { gRun.reset(); } } stopRun;
    Screen screen;
    CursesAsker ui;
    std::vector<std::string> replay;
    bool recoveryAsked = false;
    size_t held = 0;       // answers of `replay` the journal holds already
    bool opened = false;   // the open review was shown
    std::string notice;
    for (;;) {
        std::error_code ec;
        bool fresh = !fs::exists(path, ec);
        Document doc(path);
        tt::Diagnostics diags;
        if (!fresh) doc.load(diags);
        ui.attach(doc, fresh, std::exchange(replay, {}));
        if (!notice.empty()) ui.say(std::exchange(notice, ""));
        try {
            if (!recoveryAsked) {
                recoveryAsked = true;
                std::string note;
                try {
                    replay = recoverJournal(ui, journal, mode, note);
                } catch (const GoBack&) {
                    replay = recoverJournal(ui, journal, RecoverMode::Fresh, note);   // Esc: start afresh
                }
                journal.armCrashMarker();
                if (!replay.empty()) {
                    held = replay.size();
                    notice = note;
                    continue;
                }
                if (!note.empty()) ui.say(note);
            }
            JournalAsker journalled(ui, journal, std::exchange(held, 0));
            JournalNotice noticed(journalled, journal);
            Session session(doc, noticed, &journal);
            // The deck as opened: its problems first (once, not again after Esc).
            if (!fresh && !opened) ui.openReview();
            opened = true;
            Outcome o = fresh ? session.guided() : session.menu();
            journal.clear();
            // A new deck just saved: go on in the menu (run, summary, more edits).
            if (fresh && o == Outcome::Saved && !ui.quitRequested()) {
                notice = "saved " + path + "; the model can now be edited, run (F3) or quit (F10)";
                continue;
            }
            return 0;
        } catch (const GoBack&) {
            replay = journal.lines();
            if (!replay.empty()) replay.pop_back();
            journal.reset(replay);
            held = replay.size();
        } catch (const QuitNow&) {
            journal.clear();
            return 0;
        }
    }
}
