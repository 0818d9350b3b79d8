// The guided setup's flexible beam (Wizard::flexBeam, beam.cpp): the beam
// questions as a table, the answers turned into a tt::flex::BeamSpec, and
// tt::flex::checkSpec's messages in the words of the questions. UI-free, so
// that the unit tests reach every piece.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "flex/beam.hpp"
#include "model/spec.hpp"

namespace tt::setup {

// One beam question: the name the messages use, the prompt, the help line and
// the default ("" = required).
struct BeamQuestion {
    const char* name;
    const char* prompt;
    const char* help;
    const char* dflt;
};

// In the order asked: LENGTH, EI, GJ, EA, MASS/LENGTH, ROTARY, TIP MASS,
// TIP INERTIA, ELEMENTS, MODES, ROOT, AXIS, ORIGIN, ZETA, YREF, KEEP RIGID,
// FIRST NODE (treeflx's options, setup/treeflx/main.cpp).
const std::vector<BeamQuestion>& beamQuestions();

// The syntax of answer `text` to question i ("" when it parses).
std::string beamSyntax(int i, const std::string& text);

// The beam of the answers given so far (answers[i] for the first
// answers.size() questions, "" = the default); the questions not answered yet
// take neutral values that checkSpec accepts (a tip mass for a beam whose
// MASS/LENGTH is 0 until TIP MASS is asked). `zeta` gets ZETA.
flex::BeamSpec beamOf(const std::vector<std::string>& answers, double* zeta = nullptr);

// flex::checkSpec's message ("--ei-y: must be positive, got 0") with the
// option names replaced by the names of the questions ("EI y: ...").
std::string beamMessage(const std::string& checkSpecMessage);

// The cards of the computed beam as the guided setup writes them into the
// deck: BODY id FLEX first, then NODE, MODE and SHAPE exactly as treeflx
// writes them (flex::addBeamToSpec, the same values and omissions).
struct BeamCards {
    std::vector<std::string> comments;                    // "$ treeset beam: ..." (flex::beamHeader)
    std::vector<std::pair<std::string, std::vector<std::string>>> cards;   // name, field texts
};
BeamCards beamCards(const flex::BeamSpec& spec, const flex::BeamModel& model, int body, double zeta);

// Adds the GSTIFF cards of treeflx --geometric --gstiff-nodes (flex::
// beamGeometricStiffness, flex::addGeometricStiffnessToSpec: the inertia loads
// and unit forces at `loadNodes`) and treeflx's comment line saying so.
void addGeometricCards(BeamCards& cards, const flex::BeamModel& model, int body, const std::vector<int>& loadNodes);

// Everything a guided beam was made from: the answers to beamQuestions() and
// the geometric-stiffness answers. The comment lines written with the cards
// record all of it, so that the beam can be computed again (Wizard::recomputeBeam).
struct BeamAnswers {
    std::vector<std::string> answers;   // one per question of beamQuestions()
    bool geometric = false;             // GSTIFF cards (treeflx --geometric)
    std::string loadNodes;              // point-load nodes, blank-separated, or "none"
};

// The answers recorded in the comment lines of a beam ("$ treeset beam: ..."
// or treeflx's "$ treeflx: ..." header, flex::beamHeader); nullopt when the
// lines are not a complete header.
std::optional<BeamAnswers> beamAnswersOf(const std::vector<std::string>& comments);

// The point-load nodes of answer `text` ("" = the tip node, "none" = none) for
// a beam of nodes first..last; nullopt and `why` when it is no such list.
std::optional<std::vector<int>> loadNodesOf(const std::string& text, int first, int last, std::string* why = nullptr);

}  // namespace tt::setup
