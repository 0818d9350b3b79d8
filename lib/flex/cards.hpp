// Cards for a FLEX body made by treeflx: BODY, NODE, MODE and SHAPE in the
// deck's fixed format (../shared/spec/deck.md §1), free-field when a value does
// not fit in its 12 columns. Values are written exactly (shortest round trip,
// tt::formatReal), in the same normal form as the deck writer (deck/writer.cpp),
// so that reading and rewriting a treeflx deck gives the same bytes.
#pragma once
#include <string>
#include <string_view>
#include <vector>
#include "util/format.hpp"   // tt::formatReal, the deck writer's number form
#include "flex/beam.hpp"
#include "flex/geometric.hpp"
#include "model/spec.hpp"

namespace tt::flex {

// One field of a card: blank, an integer, a real or a keyword.
struct Field {
    enum class Kind { Blank, Int, Real, Text } kind = Kind::Blank;
    long long i = 0;
    double r = 0;
    std::string text;
    static Field blank() { return {}; }
    static Field integer(long long v) { Field f; f.kind = Kind::Int; f.i = v; return f; }
    static Field real(double v) { Field f; f.kind = Kind::Real; f.r = v; return f; }
    static Field keyword(std::string v) { Field f; f.kind = Kind::Text; f.text = std::move(v); return f; }
};

// One card, lines ending in '\n': fixed format (name in columns 1–8, six
// 12-column fields per line, values left-justified, "+" continuation lines),
// or free field (`NAME,v1,…,v6` / `+,v7,…`) when any value is longer than 12
// characters. Trailing blank fields are left off; lines carry no trailing blanks.
std::string formatCard(std::string_view name, const std::vector<Field>& fields);

// The model's cards as deck entries of body `body`: an optional `BODY body FLEX`,
// one NODE per node, one MODE per mode (MODE numbers 1…NM, damping `zeta`) and a
// SHAPE for every node that moves in the mode (a node whose six components are
// all exactly 0 has none).
void addBeamToSpec(const BeamModel& model, int body, double zeta, bool withBody, ModelSpec& spec);

// The nonzero entries (I ≤ J) of the geometric stiffness matrices as GSTIFF
// entries of body `body` (deck reference §9).
void addGeometricStiffnessToSpec(const BeamGeometricStiffness& gs, int body, ModelSpec& spec);

// Writes spec's BODY, NODE, MODE, SHAPE and GSTIFF entries in that order (the other
// cards are not treeflx's). A NODE's inertia continuation and a SHAPE's rotation
// continuation are left off when all six (three) values are exactly 0 (blank = 0).
std::string writeFlexCards(const ModelSpec& spec);

// "$ treeflx: …" comment lines listing the inputs and the frequencies.
std::string beamHeader(const BeamSpec& spec, const BeamModel& model, int body, double zeta);

}  // namespace tt::flex
