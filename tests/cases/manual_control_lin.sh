#!/usr/bin/env bash
# Program outputs and numbers quoted in manual/control.md and
# manual/linearization.md:
#   control.md §4.2   the listing's continuous quadruple of (2s + 1)/(s² + 3s + 2)
#                     fed by CONNECT S1 C3 -1.0, CONNECT C3 A1 (the page's
#                     block, line by line), and its controllable canonical form
#                     by hand (A = [0 1; −2 −3], B = [0; −1], C = [1 2]);
#   control.md §5     the algebraic-loop message of the page's fragment, with
#                     the CONNECT card on line 10, exit status 2, no output file;
#   linearization.md  the .m script of a pendulum (m = 1 kg, l = 1 m, C = 0.2,
#                     POT sensor, TMOTOR) against the page's block (numbers to
#                     1e-9: A = [0 1; −g/l −c/(m l²)], B = [0; 1/(m l²)]); the
#                     damped pendulum of the example (m = 2, l = 1.5, C = 0.3):
#                     its A, eigenvalues −c/(2 m l²) ± i √(g/l − (c/(2 m l²))²),
#                     frequency √(g/l)/2π and damping ratio, by hand and from
#                     the .lin's eigenvalue table, rounded as on the page.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
TOP=$PWD
BIN=${TT_BIN:-$PWD/build}
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_control_lin.XXXXXX")
trap 'rm -rf "$T"' EXIT
C=$TOP/manual/control.md
L=$TOP/manual/linearization.md
cd "$T"

# ---- control.md §4.2: the TF's quadruple in the listing --------------------------------
cat > tf.dat <<'EOD'
BODY    1           RIGID       1.0         0.0         0.0         0.0
+       1.0         1.0         1.0
HINGE   1           0           0           GIMBAL
HROT    1           0.0         0.0         1.0
SENSOR  1           POT         1           1
ACTUATOR1           TMOTOR      1           1
TF      3           1           2
+       2.0         1.0         1.0         3.0         2.0
CONNECT S1          C3          -1.0
CONNECT C3          A1
TIME    0.0         1.0         0.1
EOD
if "$BIN/treetops" tf.dat > tf.log 2>&1; then
    fenced_block "$C" "CONTINUOUS QUADRUPLE" > exp_quad
    n=$(wc -l < exp_quad)
    grep -A $((n - 1)) '^CONTINUOUS QUADRUPLE' tf.out > act_quad
    same_block manual_control_tf_quadruple exp_quad act_quad
    fenced_block "$C" "TF      3           1           2" > exp_card
    grep -A1 '^ *[0-9]*| TF      3' tf.out | sed 's/^ *[0-9]*| //' > act_card
    same_block manual_control_tf_card_echo exp_card act_card
else fail manual_control_tf_runs "$(tail -1 tf.log)"; fi
# by hand: α = (3, 2), β = (0, 2, 1); ẋ2 = −2 x1 − 3 x2 + u, y = (β2 − β0 α2) x1 + (β1 − β0 α1) x2 = x1 + 2 x2;
# u = −S1 (the CONNECT gain folded into B)
if grep -qE '^ +dC3\.X2 +-2 +-3$' act_quad && grep -qE '^ +dC3\.X2 +-1$' act_quad && grep -qE '^ +A1 +1 +2$' act_quad; then
    pass manual_control_tf_canonical_form
else fail manual_control_tf_canonical_form "A, B, C are not [0 1; -2 -3], [0; -1], [1 2]"; fi

# ---- control.md §5: the algebraic loop --------------------------------------------------------
{ cat <<'EOD'
BODY    1           RIGID       1.0         0.0         0.0         0.0
+       1.0         1.0         1.0
NODE    1           1           0.0         1.0         0.0
HINGE   1           0           0           GIMBAL
HTRAN   1           0.0         1.0         0.0
EOD
  fenced_block "$C" "CONNECT S1          A1          -2.0"
  echo "TIME    0.0         1.0         0.1"; } > loop.dat
"$BIN/treetops" loop.dat > loop.log 2>&1
rc=$?
fenced_block "$C" "error: algebraic loop" > exp_loop
grep 'error:' loop.log > act_loop
same_block manual_control_loop_message exp_loop act_loop
if [ $rc -eq 2 ] && [ ! -e loop.out ] && [ ! -e loop.csv ]; then pass manual_control_loop_exit
else fail manual_control_loop_exit "exit $rc, files: $(ls loop.* | tr '\n' ' ')"; fi

# ---- linearization.md: the .m script ------------------------------------------------------------
cat > m.dat <<'EOD'
BODY    1           RIGID       1.0         0.0         0.0         -1.0
+       0.0         0.0         0.0
HINGE   1           0           0           GIMBAL
HROT    1           1.0         0.0         0.0
HSPRING 1           1           0.0         0.2
SENSOR  1           POT         1           1
ACTUATOR1           TMOTOR      1           1
GRAVITY 0.0         0.0         -9.81
LINEAR  0.0
TIME    0.0         1.0         0.1
EOD
if "$BIN/treetops" m.dat > m.log 2>&1; then
    fenced_block "$L" "StateName = {'H1.Q1'; 'H1.U1'};" > exp_m
    grep -v '^%' m.m > act_m
    same_block manual_linearization_m_script exp_m act_m 1e-9
else fail manual_linearization_m_runs "$(tail -1 m.log)"; fi

# ---- linearization.md: the example --------------------------------------------------------------------
read -r a21 a22 re im f z < <(awk 'BEGIN { m = 2; l = 1.5; g = 9.81; c = 0.3; s = c / (2 * m * l * l); w = sqrt(g / l)
    printf "%.10g %.10g %.10g %.10g %.10g %.10g\n", -g / l, -c / (m * l * l), -s, sqrt(w * w - s * s), w / (2 * 3.141592653589793), s / w }')
phrase="A = [[0, 1], [−g/l, −c/(m l²)]] = [[0, 1], [−6.54, −0.0667]]"
quoted manual_linearization_example_a21 $L "$phrase" -6.54 "$a21"
quoted manual_linearization_example_a22 $L "$phrase" -0.0667 "$a22"
quoted manual_linearization_example_re $L "eigenvalues are −0.033 ± 2.557i" -0.033 "$re"
quoted manual_linearization_example_im $L "eigenvalues are −0.033 ± 2.557i" 2.557 "$im"
quoted manual_linearization_example_freq $L "a 0.407 Hz mode with damping ratio 0.013" 0.407 "$f"
quoted manual_linearization_example_zeta $L "a 0.407 Hz mode with damping ratio 0.013" 0.013 "$z"
sed -e 's/^BODY    1           RIGID       1.0         0.0         0.0         -1.0$/BODY    1           RIGID       2.0         0.0         0.0         -1.5/' \
    -e 's/^HSPRING 1           1           0.0         0.2$/HSPRING 1           1           0.0         0.3/' m.dat > ex.dat
if "$BIN/treetops" ex.dat > ex.log 2>&1; then
    read -r lre lim lf lz < <(awk '/^Eigenvalues/ { on = 1; next } on && $1 == 2 { print $2, $3, $4, $5; exit }' ex.lin)
    quoted manual_linearization_example_re_run $L "eigenvalues are −0.033 ± 2.557i" -0.033 "$lre"
    quoted manual_linearization_example_im_run $L "eigenvalues are −0.033 ± 2.557i" 2.557 "$lim"
    quoted manual_linearization_example_freq_run $L "a 0.407 Hz mode with damping ratio 0.013" 0.407 "$lf"
    quoted manual_linearization_example_zeta_run $L "a 0.407 Hz mode with damping ratio 0.013" 0.013 "$lz"
else fail manual_linearization_example_runs "$(tail -1 ex.log)"; fi

# ---- limits.md §5 quotes the same pendulum's −g/l and its relative error ----------------
LIM=$TOP/manual/limits.md
if [ -s m.m ]; then
    a=$(sed -n 's/^ *-\([0-9.e-]*\) -0\.2.*/-\1/p' m.m)
    quoted manual_limits_lin_minus_g $LIM "−g/l comes out as −9.809999999998368 instead of −9.81" -9.809999999998368 "$a" 1e-9
    re=$(awk -v a="$a" 'BEGIN { e = (a + 9.81) / 9.81; if (e < 0) e = -e; printf "%.3g", e }')
    if _flat < "$LIM" | grep -qF "a relative error of 2·10⁻¹³" && awk -v e="$re" 'BEGIN { exit !(e < 2e-12) }'; then pass "manual_limits_lin_error (run $re)"
    else fail manual_limits_lin_error "relative error $re"; fi
fi
