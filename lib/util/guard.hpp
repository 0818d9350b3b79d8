// The outermost frame of every program: whatever is thrown ends the program
// with a clear message and a documented exit status, never abort() (134).
#pragma once
#include <exception>
#include <iostream>
#include <new>

namespace tt {

// Exit status of an internal error (an exception no code path expected):
// sysexits.h's EX_SOFTWARE.
inline constexpr int kExitInternal = 70;

// Runs body() and returns its exit status. Out of memory is a failure of the
// run (status 1); any other escaped exception is an internal error (status 70).
template <class Body>
int guardedMain(const char* program, Body&& body) noexcept {
    try {
        return body();
    } catch (const std::bad_alloc&) {
        std::cerr << program << ": error: out of memory; the model or the run needs more memory than this "
                  << "machine gives it (reduce the sizes in the deck, or run it on a larger machine)\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << program << ": internal error: " << e.what()
                  << "\n" << program << ": this is a bug in " << program << "; please report it with the input that caused it\n";
        return kExitInternal;
    } catch (...) {
        std::cerr << program << ": internal error: an unknown exception\n"
                  << program << ": this is a bug in " << program << "; please report it with the input that caused it\n";
        return kExitInternal;
    }
}

}  // namespace tt
