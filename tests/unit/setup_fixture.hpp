// Test helpers for the setup core (setup/core): an Asker that answers from a
// script and records what it was asked and told, and a scratch deck path.
#pragma once
#include <deque>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <unistd.h>
#include <vector>
#include "core/question.hpp"

namespace tt::test {

// Answers from a script; records every question, refusal, message and problem.
// Running out of answers ends the input (EndOfInput), as at the end of a file.
struct ScriptAsker : setup::Asker {
    std::deque<std::string> answers;
    std::vector<setup::Question> asked;
    std::vector<std::string> errors, said, problems;
    explicit ScriptAsker(std::initializer_list<std::string> a) : answers(a) {}
    std::string line(const setup::Question& q) override {
        asked.push_back(q);
        if (answers.empty()) throw setup::EndOfInput();
        std::string s = answers.front();
        answers.pop_front();
        return s;
    }
    void say(const std::string& t) override { said.push_back(t); }
    void error(const std::string& t) override { errors.push_back(t); }
    void problem(const std::string& t) override { problems.push_back(t); }
};

// A path `name` in a folder of this test process (created), tt_<tag>_<pid>.
inline std::string scratchDeck(const std::string& tag, const std::string& name) {
    namespace fs = std::filesystem;
    fs::path d = fs::temp_directory_path() / ("tt_" + tag + "_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return (d / name).string();
}

}  // namespace tt::test
