// The guided setup: one wizard per section, in the order (title,
// bodies, nodes, hinges, connections, functions, sensors, actuators,
// controller blocks and their connections, run control, outputs,
// linearization), each asking its questions through an Asker and adding the
// cards it builds to a Document. The editor (add/edit a card field by field)
// uses the same field questions.
#pragma once
#include <optional>
#include <string>
#include "core/beam.hpp"
#include "core/catalogue.hpp"
#include "core/document.hpp"
#include "core/question.hpp"

namespace tt::setup {

// What DOF `dof` of hinge `hinge` is: "rotation about x", "translation along
// (1, 1, 0)", "SPHERE rotation, rate about the body's y axis ..."; "" when none.
std::string dofMeaning(const ModelSpec& spec, int hinge, int dof);

class Wizard {
public:
    Wizard(Document& doc, Asker& ui) : doc_(doc), ui_(ui) {}
    void run();                       // every section in order
    void section(Section s);

    // The question for field i of `card` (label "BODY 1"), with the current
    // model as context; `owner` is the body or hinge of a Node/Dof/Mode field;
    // `dflt` replaces the catalogue default (the old value when editing).
    Question fieldQuestion(const std::string& label, const std::string& card, int i, int owner = 0,
                           std::optional<std::string> dflt = {}, bool required = false) const;
    std::string field(const std::string& label, const std::string& card, int i, int owner = 0,
                      std::optional<std::string> dflt = {}, bool required = false, Validator extra = {});

    // Every field of a card, in order (the editor's "add" and "edit"):
    // `old` gives the defaults when editing.
    Item askCard(const std::string& name, const Item* old = nullptr, int index = -1);

    // One function generator (also used inline by prescribed motion).
    void askFunc(int id);
    Item funcCard(int id);
    // A TF, ZTF, SS, SUM or LIMIT block card, its coefficients counted from its sizes.
    Item blockCard(const std::string& card, int id);
    // A new card of repeated fields (OUTPUT, FUNC, TF, ZTF, SS, USERPAR).
    Item newRepeatedCard(const std::string& name);
    // Output names checked against the model, at most `max` of them (0: any).
    std::vector<std::string> askOutputNames(size_t max);

    // The cards added or replaced since the last check (Document::unit()):
    // validates the whole model and shows at once the problems located at
    // those cards (Asker::problem). During the full guided setup, problems
    // that a later section will settle (a body without its hinge yet, an
    // actuator not yet connected, a node not yet used) are left to the review.
    // Returns the number shown.
    int checkUnit();

    // A FLEX body from a uniform beam (core/beam.cpp): the beam questions,
    // the frequencies, then BODY, NODE, MODE and SHAPE cards in the deck.
    void flexBeam(int body);
    // The beam data recorded with the cards of FLEX body `body` (the comment
    // lines before its first NODE card, core/beam.hpp beamAnswersOf); the
    // header's first item and line count in headerAt, headerLines.
    std::optional<BeamAnswers> beamOfBody(int body, int* headerAt = nullptr, int* headerLines = nullptr) const;
    // Editing a beam: the beam questions again, the recorded answers as
    // defaults; the body's old NODE, MODE, SHAPE, GSTIFF (and GEOMSTIF) cards
    // and comment lines are replaced by the new ones. false when the body has
    // no recorded beam data.
    bool recomputeBeam(int body);

    // SNOISE, SQUANT and SLAG of a sensor; JETLOGIC of a JET (extensions).
    void sensorExtensions(int sensor);
    void jetLogic(int actuator);

private:
    void title();
    void bodies();
    void nodes();
    void hinges();
    void hinge(int body);
    void hingeDofs(int body, bool sphere, int nrot, int ntran);
    void connections();
    void functions();
    void sensors();
    void actuators();
    void controller();
    void links();
    void run_();
    void outputs();
    void linear();
    void gravityAndModes();
    void flexInclude(int body);
    BeamCards askBeam(int body, const std::optional<BeamAnswers>& recorded, bool& geomOff);
    void writeBeam(const BeamCards& cards, int body, bool geomOff, bool withBody);
    // One field of an extension card, checked also by the simulation's own
    // checks on the card (`sofar`: its fields before field i).
    std::string extField(const std::string& label, const std::string& card, int i, const std::vector<std::string>& sofar,
                         std::optional<std::string> dflt = {});
    // The validator of field i of card `name` by the simulation's checks.
    Validator simCheck(const std::string& name, const std::vector<std::string>& sofar, int i,
                       const std::vector<std::string>& rest = {}, int index = -1) const;
    void userBlock();
    // The editor's question for field i of `name` (v: the answers so far).
    Question cardField(const std::string& name, const std::vector<std::string>& v, int i, const std::string& label,
                       const std::optional<std::string>& d, const Item* old, int index) const;
    static std::string oldAxis(const Item* old, int i);
    int add(Item card);   // doc_.add, then checkUnit()

    std::vector<std::string> axis(const std::string& prompt, const std::string& dflt);
    std::vector<std::string> reals(const std::string& prompt, int count, const std::string& help);
    int newId(const std::string& label, const std::vector<int>& used);
    Context context() const { return Context{doc_.spec()}; }

    Document& doc_;
    Asker& ui_;
    bool guided_ = false;                 // inside run(): every section follows in order
    Section current_ = Section::Title;    // the section being asked
};

}  // namespace tt::setup
