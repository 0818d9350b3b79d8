// readDeck: the lexer of ../shared/spec/deck.md §1. Splits files into lines,
// lines into cards and raw fields (fixed or free field), follows INCLUDEs.
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <fmt/format.h>
#include "deck/deck.hpp"
#include "deck/document.hpp"

namespace fs = std::filesystem;

namespace tt {

void DeckDeleter::operator()(Deck* d) const { delete d; }

bool isTextCard(const std::string& upperName) {
    return upperName == "TITLE" || upperName == "INCLUDE" || upperName == "USERLIB";
}

namespace {

constexpr int kMaxIncludeDepth = 16;

std::string trimmed(std::string_view s) {
    size_t b = s.find_first_not_of(' ');
    if (b == std::string_view::npos) return {};
    size_t e = s.find_last_not_of(' ');
    return std::string(s.substr(b, e - b + 1));
}

std::string sizeWhy(long size, long limit) {
    if (limit < kMaxFileBytes)
        return fmt::format("the deck and its INCLUDE files would exceed {} bytes in all (split the model, or INCLUDE "
                           "a file once)", kMaxDeckBytes);
    return fmt::format("{} bytes or more, above the limit of {} bytes per file", size, kMaxFileBytes);
}

std::string rtrimmed(const std::string& s) {
    size_t e = s.find_last_not_of(' ');
    return e == std::string::npos ? std::string() : s.substr(0, e + 1);
}

// Reads a regular file of at most `limit` bytes. O_NONBLOCK so that opening a
// FIFO never blocks; fstat before reading, so that a device (/dev/zero) or a
// FIFO is refused instead of read without end.
bool readWholeFile(const std::string& path, long limit, std::string& content, std::string& why) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        why = std::strerror(errno);
        return false;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) why = std::strerror(errno);
    else if (S_ISDIR(st.st_mode)) why = "is a directory";
    else if (!S_ISREG(st.st_mode)) why = "not a regular file (a device, FIFO or socket); a deck and its INCLUDEs must be regular files";
    else if (st.st_size > limit) why = sizeWhy(static_cast<long>(st.st_size), limit);
    char buf[65536];
    while (why.empty()) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) why = std::strerror(errno);
        if (n <= 0) break;
        content.append(buf, static_cast<size_t>(n));
        if (static_cast<long>(content.size()) > limit) why = sizeWhy(static_cast<long>(content.size()), limit);  // it grew
    }
    ::close(fd);
    return why.empty();
}

std::string canonicalOf(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? path : p.string();
}

class Reader {
public:
    Reader(Deck& deck, Diagnostics& diags) : deck_(deck), diags_(diags) {}

    // Reads one file into the deck; `stack` holds the files including it.
    void readFile(const std::string& path, int depth, const SourceLoc* includedAt);

private:
    struct Open {        // the card continuation lines attach to, per file
        int card = -1;
        bool afterInclude = false;
    };
    void readLine(int fileIndex, int lineIndex, Open& open);
    void startCard(int fileIndex, int lineIndex, Open& open, bool bad);
    void continueCard(int fileIndex, int lineIndex, Open& open, bool bad);
    void include(int cardIndex, int depth);
    // Appends the six fields of one line to `card`, starting at byte `from`.
    void sliceFixed(Card& card, const Line& line, const std::string& file, size_t from);
    void sliceFree(Card& card, const Line& line, const std::string& file, size_t from);
    bool checkCharacters(const std::string& file, const Line& line);
    std::vector<Line> splitLines(const std::string& path, const std::string& content, std::vector<bool>& tooLong);

    Deck& deck_;
    Diagnostics& diags_;
    std::vector<std::pair<std::string, std::string>> stack_;  // canonical, path
    long bytesRead_ = 0, linesRead_ = 0;   // over all files, for the deck limits
    int filesIncluded_ = 0;
    bool stopped_ = false;                 // a deck limit was reached: read no more INCLUDEs
};

void Reader::readFile(const std::string& path, int depth, const SourceLoc* includedAt) {
    std::string canonical = canonicalOf(path);
    // §1: an INCLUDE cycle is an error naming the cycle.
    for (size_t k = 0; k < stack_.size(); ++k) {
        if (stack_[k].first != canonical) continue;
        std::string cycle;
        for (size_t j = k; j < stack_.size(); ++j) cycle += stack_[j].second + " -> ";
        diags_.error(*includedAt, fmt::format("INCLUDE cycle: {}{}", cycle, path));
        return;
    }
    if (includedAt && stopped_) return;
    if (includedAt && ++filesIncluded_ > kMaxIncludedFiles) {
        // counted with repeats, so a fan-out of INCLUDEs (no cycle) ends here quickly
        diags_.error(*includedAt, fmt::format("more than {} INCLUDE files read (a file INCLUDEd n times counts n "
                                              "times): \"{}\" is not read; INCLUDE each file once", kMaxIncludedFiles, path));
        stopped_ = true;
        return;
    }
    std::string content, why;
    const long budget = std::min(kMaxFileBytes, kMaxDeckBytes - bytesRead_);
    if (!readWholeFile(path, budget, content, why)) {
        if (budget < kMaxFileBytes && why == sizeWhy(0, budget)) stopped_ = true;   // the deck's byte budget is spent
        if (includedAt) diags_.error(*includedAt, fmt::format("cannot read INCLUDE file \"{}\": {}", path, why));
        else diags_.error({}, fmt::format("cannot read deck \"{}\": {}", path, why));
        if (deck_.files.empty()) deck_.files.push_back({path, "", depth, {}});
        return;
    }
    int fileIndex = static_cast<int>(deck_.files.size());
    deck_.files.push_back({path, canonical, depth, {}});
    bytesRead_ += static_cast<long>(content.size());
    std::vector<bool> tooLong;
    deck_.files[fileIndex].lines = splitLines(path, content, tooLong);
    content = std::string();
    stack_.push_back({canonical, path});
    Open open;
    for (int li = 0; li < static_cast<int>(deck_.files[fileIndex].lines.size()); ++li) {
        if (tooLong[static_cast<size_t>(li)]) {   // reported by splitLines; its card is not read
            deck_.files[fileIndex].lines[li].kind = LineKind::Bad;
            open = Open{};
            continue;
        }
        readLine(fileIndex, li, open);
        int ci = open.card;
        const Line& line = deck_.files[fileIndex].lines[li];
        if (line.kind == LineKind::Card && ci >= 0 && deck_.cards[ci].name == "INCLUDE") {
            include(ci, depth);
            open = Open{-1, true};
        }
    }
    stack_.pop_back();
}

// Splits a file into lines; a final line ending does not start another line. A
// line longer than kMaxLineBytes is cut there and flagged in `tooLong`; past
// kMaxDeckLines lines in all, the rest of the file is left out.
std::vector<Line> Reader::splitLines(const std::string& path, const std::string& content, std::vector<bool>& tooLong) {
    std::vector<Line> lines;
    size_t start = 0;
    while (start < content.size()) {
        if (++linesRead_ > kMaxDeckLines) {
            diags_.error({path, static_cast<int>(lines.size()) + 1, 1},
                         fmt::format("more than {} lines in the deck and its INCLUDE files: the rest is not read "
                                     "(split the model)", kMaxDeckLines));
            stopped_ = true;
            break;
        }
        size_t nl = content.find('\n', start);
        size_t end = nl == std::string::npos ? content.size() : nl;
        Line line;
        line.number = static_cast<int>(lines.size()) + 1;
        const bool cut = end - start > static_cast<size_t>(kMaxLineBytes);
        line.text = content.substr(start, cut ? static_cast<size_t>(kMaxLineBytes) : end - start);
        if (cut)
            diags_.error({path, line.number, static_cast<int>(kMaxLineBytes) + 1},
                         fmt::format("line longer than {} characters (the limit of a free-field line): split it with "
                                     "\"+,\" continuation lines", kMaxLineBytes));
        tooLong.push_back(cut);
        lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

// §1: TABs, other control characters and non-ASCII bytes are errors.
bool Reader::checkCharacters(const std::string& file, const Line& line) {
    for (size_t i = 0; i < line.text.size(); ++i) {
        unsigned char ch = static_cast<unsigned char>(line.text[i]);
        std::string what;
        if (ch == '\t') what = "TAB character (the deck takes blanks only)";
        else if (ch == '\r') what = "carriage return (DOS line ending) in the deck";
        else if (ch < 0x20 || ch == 0x7f) what = fmt::format("control character 0x{:02X} in the deck", ch);
        else if (ch >= 0x80) what = fmt::format("non-ASCII byte 0x{:02X} in the deck", ch);
        else continue;
        diags_.error({file, line.number, static_cast<int>(i) + 1}, what);
        return false;
    }
    return true;
}

void Reader::readLine(int fileIndex, int lineIndex, Open& open) {
    DeckFile& df = deck_.files[fileIndex];
    Line& line = df.lines[lineIndex];
    bool bad = !checkCharacters(df.path, line);
    std::string text = rtrimmed(line.text);
    if (text.empty()) {
        line.kind = bad ? LineKind::Bad : LineKind::Blank;
        return;
    }
    if (text[0] == '$') {
        line.kind = bad ? LineKind::Bad : LineKind::Comment;
        return;
    }
    if (text[0] == '+') continueCard(fileIndex, lineIndex, open, bad);
    else startCard(fileIndex, lineIndex, open, bad);
}

void Reader::startCard(int fileIndex, int lineIndex, Open& open, bool bad) {
    DeckFile& df = deck_.files[fileIndex];
    Line& line = df.lines[lineIndex];
    std::string text = rtrimmed(line.text);
    Card card;
    card.loc = {df.path, line.number, 1};
    card.file = fileIndex;
    card.bad = bad;
    size_t n = 0;
    while (n < text.size() && (std::isalnum(static_cast<unsigned char>(text[n])) || text[n] == '_')) ++n;
    bool freeField = n < text.size() && text[n] == ',';
    // In fixed format the name is columns 1-8 only (ACTUATOR1 = ACTUATOR, field "1").
    if (!freeField && n > static_cast<size_t>(kNameWidth)) n = kNameWidth;
    for (size_t k = 0; k < n; ++k) card.name += static_cast<char>(std::toupper(static_cast<unsigned char>(text[k])));
    if (n == 0 || !std::isalpha(static_cast<unsigned char>(text[0]))) {
        if (!bad) diags_.error(card.loc, fmt::format(
            "expected a card name in column 1, a '$' comment or a '+' continuation, got \"{}\"", text.substr(0, 12)));
        card.bad = true;
    } else if (isTextCard(card.name)) {
        // Text cards: everything after the name (a free-field comma allowed).
        card.isText = true;
        size_t from = n;
        if (from < text.size() && text[from] == ',') ++from;
        size_t b = text.find_first_not_of(' ', from);
        card.text = b == std::string::npos ? std::string() : text.substr(b);
        card.textLoc = {df.path, line.number, static_cast<int>(b == std::string::npos ? n + 2 : b + 1)};
    } else if (freeField) {
        line.freeField = true;
        sliceFree(card, line, df.path, n + 1);
    } else {
        // Fixed format: the name fills columns 1-8, fields start in column 9.
        size_t stray = text.find_first_not_of(' ', n);
        // a line with a bad character has its one error already (one per line, not per TAB)
        if (!bad && stray != std::string::npos && stray < static_cast<size_t>(kNameWidth)) {
            diags_.error({df.path, line.number, static_cast<int>(stray) + 1},
                         fmt::format("{} card: unexpected \"{}\" in column {}: the card name takes columns 1-8 "
                                     "and the first field starts in column 9 (or write {},... in free field)",
                                     card.name, text[stray], stray + 1, card.name));
            card.bad = true;
        } else if (!bad && line.text.size() > static_cast<size_t>(kFixedWidth)) {
            // §1: the length counts trailing blanks too
            diags_.error({df.path, line.number, kFixedWidth + 1},
                         fmt::format("{} card: line longer than 80 columns in fixed format {}", card.name,
                                     text.size() > static_cast<size_t>(kFixedWidth)
                                         ? "(use free-field form for wide values)"
                                         : "(blanks after column 80: remove them)"));
            card.bad = true;
        }
        sliceFixed(card, line, df.path, kNameWidth);
    }
    line.kind = LineKind::Card;
    line.part = 0;
    line.card = static_cast<int>(deck_.cards.size());
    deck_.cards.push_back(std::move(card));
    open = Open{line.card, false};
}

void Reader::continueCard(int fileIndex, int lineIndex, Open& open, bool bad) {
    DeckFile& df = deck_.files[fileIndex];
    Line& line = df.lines[lineIndex];
    std::string text = rtrimmed(line.text);
    SourceLoc at{df.path, line.number, 1};
    if (open.card < 0 || deck_.cards[open.card].isText) {
        if (!bad) {
            if (open.afterInclude) diags_.error(at, "continuation line after an INCLUDE: a card cannot continue across an INCLUDE");
            else if (open.card >= 0) diags_.error(at, fmt::format("continuation line after a {} card: text cards have no continuation", deck_.cards[open.card].name));
            else diags_.error(at, "continuation line without a card above it");
        }
        line.kind = LineKind::Bad;
        return;
    }
    Card& card = deck_.cards[open.card];
    card.bad = card.bad || bad;
    line.kind = LineKind::Continuation;
    line.card = open.card;
    line.part = card.lineCount++;
    if (text.size() > 1 && text[1] == ',') {
        line.freeField = true;
        sliceFree(card, line, df.path, 2);
        return;
    }
    size_t comma = text.find(',');
    if (!bad && comma != std::string::npos && comma < static_cast<size_t>(kNameWidth)) {
        diags_.error({df.path, line.number, static_cast<int>(comma) + 1},
                     fmt::format("{} card: a free-field continuation line starts with \"+,\"", card.name));
        card.bad = true;
    } else if (!bad && line.text.size() > static_cast<size_t>(kFixedWidth)) {
        diags_.error({df.path, line.number, kFixedWidth + 1},
                     fmt::format("{} card: continuation line longer than 80 columns in fixed format {}", card.name,
                                 text.size() > static_cast<size_t>(kFixedWidth)
                                     ? "(use free-field form for wide values)"
                                     : "(blanks after column 80: remove them)"));
        card.bad = true;
    }
    sliceFixed(card, line, df.path, kNameWidth);
}

// Fixed format: six 12-column fields; a value may sit anywhere in its field.
void Reader::sliceFixed(Card& card, const Line& line, const std::string& file, size_t from) {
    std::string text = rtrimmed(line.text);
    for (int k = 0; k < kFieldsPerLine; ++k) {
        size_t start = from + static_cast<size_t>(k) * kFieldWidth;
        Field f;
        f.loc = {file, line.number, static_cast<int>(start) + 1};
        if (start < text.size()) f.text = trimmed(text.substr(start, kFieldWidth));
        card.fields.push_back(std::move(f));
    }
}

// Free field: comma-separated, at most six on a line, blanks around values ignored.
void Reader::sliceFree(Card& card, const Line& line, const std::string& file, size_t from) {
    std::string text = rtrimmed(line.text);
    int count = 0;
    size_t pos = from;
    while (true) {
        size_t comma = text.find(',', pos);
        size_t end = comma == std::string::npos ? text.size() : comma;
        std::string piece = text.substr(pos, end - pos);
        size_t b = piece.find_first_not_of(' ');
        Field f;
        f.loc = {file, line.number, static_cast<int>(pos + (b == std::string::npos ? 0 : b)) + 1};
        f.text = trimmed(piece);
        if (count == kFieldsPerLine) {
            diags_.error(f.loc, fmt::format("{} card: more than six fields on a free-field line "
                                            "(continue with a \"+,\" line)", card.name));
            card.bad = true;
            break;
        }
        card.fields.push_back(std::move(f));
        ++count;
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    // Missing trailing fields are blank, located just past the line's end.
    for (; count < kFieldsPerLine; ++count)
        card.fields.push_back({"", {file, line.number, static_cast<int>(text.size()) + 1}});
}

void Reader::include(int cardIndex, int depth) {
    const Card& card = deck_.cards[cardIndex];
    SourceLoc at = card.textLoc;
    if (card.bad) return;
    if (card.text.empty()) {
        diags_.error(card.loc, "INCLUDE card without a path");
        return;
    }
    if (depth + 1 > kMaxIncludeDepth) {
        diags_.error(at, fmt::format("INCLUDE nested deeper than {} files: \"{}\"", kMaxIncludeDepth, card.text));
        return;
    }
    // §1: the path is relative to the folder of the including file.
    fs::path target(card.text);
    if (target.is_relative())
        target = fs::path(deck_.files[card.file].path).parent_path() / target;
    int before = static_cast<int>(deck_.files.size());
    readFile(target.lexically_normal().string(), depth + 1, &at);
    if (static_cast<int>(deck_.files.size()) > before) deck_.cards[cardIndex].included = before;
}

}  // namespace

DeckPtr readDeck(const std::string& path, Diagnostics& diags) {
    DeckPtr deck(new Deck);
    Reader reader(*deck, diags);
    reader.readFile(path, 0, nullptr);
    return deck;
}

}  // namespace tt
