#!/usr/bin/env bash
# treeset: the new user's frictions (issue 18), through a pipe into --plain.
# Each choice has a meaning on "?"; a hinge's DOFs are named by their axes;
# POT on a SPHERE rotation is refused at the field, not after the card; the
# editor asks as the guided setup does (axes as x/y/z, fields the TYPE does
# not use not asked, TACH BODY/NODE as hinge and DOF, IXX of a RIGID body
# required, TF NNUM defaulting to 0). Expected texts and cards are written by
# hand from the deck reference (manual/deck-reference.md, deck.md §3, §5).
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_frictions.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

cd "$T"
# A SPHERE hinge with one translation along x: DOFs 1-3 rotations, 4 the translation.
cat > sp.dat <<'EOF'
TITLE   Sphere
BODY    1           RIGID       1.0
+       0.1         0.1         0.1
HINGE   1           0           0           SPHERE
HTRAN   1           1.0         0.0         0.0
TIME                1.0         0.01
EOF
cp sp.dat sp.orig

printf '%s\n' "add SENSOR" 1 "?" POT 1 "?" 1 4 "" "" \
    "add SENSOR" 2 RGYRO 1 0 y "" "" \
    "add ACTUATOR" 1 HYDR 1 0 0 0 "" "" "" \
    save yes quit | "$BIN/treeset" --plain sp.dat > ed.log 2>&1
rc=$?
check treeset_choice_meanings "grep -q '^  RGYRO: rate gyro' ed.log && grep -q '^  IGYRO: integrated rate: .*the attitude angle of a SPHERE hinge' ed.log && grep -q '^  POT: potentiometer: .*not a SPHERE rotation' ed.log" \
    "$(grep -n '^  [A-Z]*:' ed.log | head -8)"
check treeset_dof_axes_named "grep -q '^  1: SPHERE rotation, rate about the body.s x axis' ed.log && grep -q '^  4: translation along x\$' ed.log" \
    "$(grep -n '^  [0-9]:' ed.log | head -5)"
check treeset_pot_sphere_refused_at_field "grep -q '^error: SENSOR 1 field NODE: POT cannot measure SPHERE rotation 1 of hinge 1' ed.log && ! grep -q '^check: error' ed.log" \
    "$(grep -n 'error' ed.log | head -4)"
check treeset_editor_hinge_dof_prompts "grep -q '^SENSOR 1 BODY: the hinge whose DOF is measured \[\]: 1' ed.log && grep -q '^SENSOR 1 NODE: the DOF of hinge 1 \[\]: 1' ed.log" \
    "$(grep -n '^SENSOR 1' ed.log | head -5)"
check treeset_editor_axis_letters "grep -q '^SENSOR 2: axis \[x\]: y' ed.log && ! grep -q 'AX:' ed.log" "$(grep -n 'SENSOR 2' ed.log | head -6)"
check treeset_editor_unused_not_asked "! grep -q '^SENSOR 1 RBODY\|^SENSOR 2 RBODY\|^SENSOR 1: axis\|^ACTUATOR 1: axis' ed.log && grep -q '^ACTUATOR 1 PARAM' ed.log" \
    "$(grep -n 'RBODY\|axis' ed.log | head -6)"
{
    head -n 5 sp.orig
    echo "SENSOR  1           POT         1           4"
    echo "SENSOR  2           RGYRO       1           0"
    echo "+       0.0         1.0         0.0"
    echo "ACTUATOR1           HYDR        1           0           0           0"
    tail -n 1 sp.orig
} > sp.expected
check treeset_editor_cards "[ $rc -eq 0 ] && cmp -s sp.dat sp.expected" "exit $rc: $(diff sp.dat sp.expected | head -6)"

# The guided setup refuses POT on a SPHERE rotation at the DOF question too.
printf '%s\n' "wizard sensors" 1 "" POT 1 2 4 "" "" no quit yes | "$BIN/treeset" --plain sp.dat > gs.log 2>&1
check treeset_guided_pot_sphere_refused "grep -q '^error: SENSOR 3 field NODE: POT cannot measure SPHERE rotation 2 of hinge 1' gs.log && grep -q '^SENSOR 3 NODE: the DOF of hinge 1 measured' gs.log" \
    "$(grep -n 'SENSOR 3' gs.log | head -5)"

# HINIT in the guided setup names each DOF's axis (GIMBAL about z, then a translation along y).
head -n 3 sp.orig > g.dat
tail -n 1 sp.orig >> g.dat
printf '%s\n' "wizard hinges" "" "" "?" "" 1 z 1 y no no no yes 0.5 "" "" "" no no quit yes | "$BIN/treeset" --plain g.dat > g.log 2>&1
check treeset_hinit_names_axes "grep -q '^HINIT 1 1: DOF 1 is the rotation about z\$' g.log && grep -q '^HINIT 1 2: DOF 2 is the translation along y\$' g.log" \
    "$(grep -n 'HINIT\|DOF' g.log | head -8)"
check treeset_sphere_meaning "grep -q '^  SPHERE: 3 rotations, Euler parameters as coordinates: any attitude, no gimbal lock' g.log && grep -q '^  GIMBAL: ' g.log" \
    "$(grep -n 'GIMBAL\|SPHERE' g.log | head -4)"

# Required as the deck reference says: IXX of a RIGID body (even when editing), not TF NNUM.
printf '%s\n' "add BODY" 2 RIGID 1 "" "" "" "" 0.1 0.1 0.1 "" "" "" "add TF" "" "" 1 "1.0" "1.0 1.0" quit yes | "$BIN/treeset" --plain sp.orig > req.log 2>&1
check treeset_rigid_ixx_required "grep -q '^error: BODY 2 IXX is required' req.log && grep -q '^BODY 2 IXX: .*\[\]: 0.1' req.log" "$(grep -n 'IXX\|error' req.log | head -5)"
check treeset_tf_nnum_default "grep -q '^TF 1 NNUM: numerator degree (<= NDEN) \[0\]: \$' req.log && grep -q '^TF 1: numerator coefficients, highest power first \[\]: 1.0' req.log" \
    "$(grep -n '^TF' req.log | head -5)"
# A FLEX body's mass properties are not asked (they come from its NODE cards).
printf '%s\n' "add BODY" 2 FLEX quit yes | "$BIN/treeset" --plain sp.orig > flex.log 2>&1
check treeset_flex_body_not_asked_mass "! grep -q '^BODY 2 MASS' flex.log && grep -q '^BODY 2 TYPE' flex.log" "$(grep -n '^BODY 2' flex.log)"

# The beam's GJ and EA: a hint for a beam that only bends (solid round section: GJ = EI/(1+nu), EA = 4 EI/r^2).
printf '%s\n' "Flexible arm" "" "" FLEX "" -1 2 1e4 "?" 5e3 "?" | "$BIN/treeset" --plain fb.dat > fb.log 2>&1
check treeset_beam_gj_ea_hints "grep -q '^GJ: .*rarely matters for a beam that only bends.*GJ = EI/(1+nu)' fb.log && grep -q '^EA: .*rarely matters for a beam that only bends.*EA = 4 EI/r^2' fb.log" \
    "$(grep -n '^GJ\|^EA' fb.log)"

# The help of a field the question requires says "required", not the catalogue's "default 0" (IXX of a RIGID body).
printf '%s\n' "" "" "" "" 1 "" "" "" "?" | "$BIN/treeset" --plain ixx.dat > ixx.log 2>&1
check treeset_required_help_agrees "grep -q '^IXX: inertia about the centre of mass (kg\*m^2); required; >= 0' ixx.log" "$(grep -n 'IXX' ixx.log)"

# "Did you mean" for an unknown card or output name.
printf '%s\n' "add SENSR" "add OUTPUT" "ENERGI" "H1.Q1" quit yes | "$BIN/treeset" --plain sp.orig > dym.log 2>&1
check treeset_did_you_mean "grep -q '^error: no card \"SENSR\" (did you mean SENSOR?)' dym.log && grep -q '^error: \"ENERGI\" is no output name (did you mean ENERGY?)' dym.log" \
    "$(grep -n '^error' dym.log)"

# Editing an HROT card whose AY, AZ are blank: the axis question's default is the old axis, blanks as 0.
printf '%s\n' 'BODY    1           RIGID       1.0' '+       0.1         0.1         0.1' 'HINGE   1           0           0' \
    'HROT    1           1.0' 'TIME                1.0         0.01' > hr.dat
printf '%s\n' "edit 3" "" "" save yes quit | "$BIN/treeset" --plain hr.dat > hr.log 2>&1
check treeset_edit_axis_default "grep -q '^HROT 1: axis \[1.0 0 0\]: ' hr.log && grep -q '^HROT    1           1.0         0.0         0.0\$' hr.dat" \
    "$(grep -n axis hr.log; grep HROT hr.dat)"

# The cards of one DOF added in the editor: what the checks refuse on a SPHERE rotation is refused at the field.
cp sp.orig one.dat
printf '%s\n' "add HSPRING" 1 1 4 10 "" "" "add HINIT" 1 1 0.5 "" 0.1 "add HPRESC" 1 2 quit | "$BIN/treeset" --plain one.dat > one.log 2>&1
check treeset_one_dof_cards_checked "grep -q '^error: HSPRING 1 1 field DOF: DOF 1 is a SPHERE rotation' one.log && grep -q '^error: HINIT 1 1 field Q0: DOF 1 is a SPHERE rotation; give its orientation on an HQUAT card' one.log && grep -q '^error: HPRESC 1 2 field DOF: DOF 2 is a SPHERE rotation' one.log && ! grep -q '^check: error' one.log" \
    "$(grep -n 'error' one.log | head -6)"

# A card whose first field names something the model has none of is not begun (its question would have no answer).
printf '%s\n' "add USERPAR" "add SNOISE" list quit | "$BIN/treeset" --plain sp.orig > none.log 2>&1
check treeset_add_needs_referent "grep -q '^error: a USERPAR card names USER block (ID), and the model has none yet: add that first' none.log && grep -q '^error: a SNOISE card names sensor (ID), and the model has none yet' none.log && grep -q '^   1 TITLE Sphere' none.log" \
    "$(grep -n 'error\|TITLE' none.log | head -4)"
