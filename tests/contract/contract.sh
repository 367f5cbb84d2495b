#!/usr/bin/env bash
# The generated-code contract, checked on real compiler output:
#   contract.sh compile CC PRECISION [syntax]
#                                      every model and method, C89 pedantic (or C++), -Werror:
#                                      the small models at -O1, so that gcc's flow-based
#                                      warnings run, linked into one program, the large ones
#                                      -fsyntax-only; with `syntax`, all -fsyntax-only (the
#                                      diagnostics that need no optimiser: all of clang's)
#   contract.sh symbols                undefined symbols are the model's libm functions;
#                                      every defined global symbol carries the prefix
#   contract.sh structure              one loop statement (the step loop; one more per
#                                      output group with points inside steps), no
#                                      allocation headers, the math macros
#   contract.sh determinism            byte-identical regeneration from another directory
#   contract.sh cli                    exit codes and messages of the irkgen CLI
#   contract.sh driver                 the --emit-driver output format and --bench
#   contract.sh split                  functions split by --max-function-lines give the
#                                      unsplit code's results bit for bit, none is longer
#   contract.sh valgrind               memcheck-clean driver runs for every method on the
#                                      crane, gl2 gl4 radau1 radau5 on the pendulum (DAE,
#                                      continuous output), --sens none
# Environment: IRKGEN (the generator), MODELS (the models/ folder), TEST_MODELS
# (tests/models: edge cases), WORK (scratch).
set -euo pipefail

: "${IRKGEN:?}" "${MODELS:?}" "${TEST_MODELS:?}" "${WORK:?}"
# The diagonally implicit methods share one emitter: esdirk4, the largest, stands for them.
METHODS="erk1 erk2 erk3 erk4 gl2 gl4 gl6 gl8 radau1 radau3 radau5 esdirk4"
STRICT_C="-std=c89 -pedantic -Wall -Wextra -Wshadow -Wdouble-promotion -Werror"
STRICT_CXX="-x c++ -std=c++11 -pedantic -Wall -Wextra -Wshadow -Wdouble-promotion -Werror"

fail() { echo "FAIL: $*" >&2; exit 1; }

floating_literals() {  # the floating-point literals of a C file, comments removed
  perl -0pe 's{/\*.*?\*/}{}gs' "$1" | grep -oE '\b[0-9]+\.[0-9]*([eE][-+]?[0-9]+)?f?' || true
}

expect_row() {  # expect_row OUTPUT LINE LABEL COUNT: line LINE of a driver's OUTPUT is LABEL and COUNT numbers
  [[ $(sed -n "$2p" <<< "$1" | awk -v label="$3" '$1 == label {print NF - 1}') == "$4" ]] ||
    fail "line $2 is not '$3' and $4 numbers: $1"
}

crane_driver() {  # crane_driver OUTDIR PREFIX INPUT [options...]: the crane's driver of 2 steps run on INPUT
  local out=$1 prefix=$2 input=$3
  shift 3
  generate crane "$out" "$prefix" --emit-driver --steps 2 "$@"
  gcc -std=c89 -O2 "$out/${prefix}integrator.c" "$out/${prefix}driver.c" -lm -o "$out/${prefix}driver"
  echo "$input" | "$out/${prefix}driver"
}

generate() {  # generate MODEL OUTDIR PREFIX [options...]; MODEL is a name in models/ or a path
  local model=$1 out=$2 prefix=$3
  shift 3
  [[ -f $model ]] || model="$MODELS/$model.irk"
  mkdir -p "$out"
  "$IRKGEN" "$model" -o "$out" --prefix "$prefix" "$@"
}

cmd_compile() {
  local cc=$1 precision=$2 level=${3:-}
  local flags=$STRICT_C
  [[ $cc == g++ || $cc == clang++ ]] && flags=$STRICT_CXX
  # -O1 so that the flow-based warnings run, without the full -O2 compile time, on the small models,
  # which reach every method, scheme and DAE form of the emitters; -fsyntax-only for the large ones
  # and where only the front end's diagnostics are wanted.
  local optimise=-O1
  [[ $level == syntax ]] && optimise=-fsyntax-only
  local dir="$WORK/compile-$cc-$precision" model name method sens
  rm -rf "$dir"
  mkdir -p "$dir/obj"
  for model in crane vanderpol powerkite pendulum kite_dae \
      "$TEST_MODELS"/{constant_linear,time_only,functions,mass_matrix,fully_implicit}.irk; do
    name=$(basename "$model" .irk)
    local level_flags=-fsyntax-only
    [[ $name =~ ^(crane|vanderpol)$ || $model == "$TEST_MODELS"/* ]] && level_flags=$optimise
    for method in $METHODS; do
      # Explicit methods refuse DAEs (cmd_cli checks the message).
      [[ $method == erk* && $name =~ ^(pendulum|kite_dae|mass_matrix|fully_implicit)$ ]] && continue
      for sens in ift-r ift ind-ad fd none adjoint; do
        # --sens none for the small edge-case models only: the shipped ones take long enough. The other
        # implicit schemes there too, and on the crane and the pendulum with gl4. The adjoint with
        # every method on the crane (each family's sweep), with gl4 and radau5 on the pendulum and
        # the test models (the DAE forms, constant and empty Jacobians).
        [[ $sens == none && $model != "$TEST_MODELS"/* ]] && continue
        if [[ $sens == adjoint && $name != crane ]]; then
          [[ $name != pendulum && $model != "$TEST_MODELS"/* ]] && continue
          [[ $method =~ ^(gl4|radau5)$ ]] || continue
        fi
        if [[ $sens =~ ^(ift|ind-ad|fd)$ ]]; then
          [[ $method == erk* ]] && continue
          [[ $model != "$TEST_MODELS"/* && ! ($method == gl4 && $name =~ ^(crane|pendulum)$) ]] && continue
        fi
        generate "$model" "$dir" "${name}_${method}_${sens//-/}_" --method "$method" --steps 3 \
          --precision "$precision" --sens "$sens" --emit-driver
        $cc $flags $level_flags -c "$dir/${name}_${method}_${sens//-/}_integrator.c" -o "$dir/obj/$name-$method-$sens.o" ||
          fail "$cc $precision $name $method --sens $sens does not compile cleanly"
      done
    done
  done
  # Continuous output: groups reading x, der(x), z and controls, inside steps and at their ends.
  generate crane "$dir" crane_out_ --method gl4 --steps 3 --precision "$precision" --output load:7 \
    --output rates:0.01,0.1
  generate pendulum "$dir" pendulum_out_ --method radau5 --steps 3 --precision "$precision" --output forces:4 \
    --output position:0.05
  # ... with the adjoint: the groups' seeds in the sweep (pendulum: a group that reads no z).
  generate crane "$dir" crane_out_adj_ --method gl4 --steps 3 --precision "$precision" --sens adjoint --output load:7 \
    --output rates:0.01,0.1
  generate pendulum "$dir" pendulum_out_adj_ --method radau5 --steps 3 --precision "$precision" --sens adjoint \
    --output position:4
  for name in crane_out pendulum_out crane_out_adj pendulum_out_adj; do
    $cc $flags $optimise -c "$dir/${name}_integrator.c" -o "$dir/obj/$name.o" ||
      fail "$cc $precision $name (continuous output) does not compile cleanly"
  done
  # Householder QR (--linear-solver qr): run-time blocks of one unknown (the crane's with gl2 and esdirk4,
  # whose solves read no factor but the reciprocal) and larger ones (gl4).
  for method in gl2 gl4 esdirk4; do
    generate crane "$dir" "crane_${method}_qr_" --method "$method" --steps 3 --precision "$precision" --linear-solver qr
    $cc $flags $optimise -c "$dir/crane_${method}_qr_integrator.c" -o "$dir/obj/crane-$method-qr.o" ||
      fail "$cc $precision crane $method --linear-solver qr does not compile cleanly"
    generate crane "$dir" "crane_${method}_qr_adj_" --method "$method" --steps 3 --precision "$precision" \
      --linear-solver qr --sens adjoint
    $cc $flags $optimise -c "$dir/crane_${method}_qr_adj_integrator.c" -o "$dir/obj/crane-$method-qr-adj.o" ||
      fail "$cc $precision crane $method --linear-solver qr --sens adjoint does not compile cleanly"
  done
  # --hessian: each family's step on the crane, erk4 on the chain (its sweep calls P_ode_jac, which writes f too),
  # DAEs, implicit equations, a model without second derivatives, and output groups inside steps and at their ends.
  for spec in crane:erk4 chain:erk4 crane:gl4 crane:radau5 crane:esdirk4 pendulum:radau5 pendulum:gl4 \
      "$TEST_MODELS"/mass_matrix.irk:radau3 \
      "$TEST_MODELS"/fully_implicit.irk:gl4 "$TEST_MODELS"/constant_linear.irk:gl4; do
    model=${spec%:*} method=${spec##*:} name=$(basename "${spec%:*}" .irk)
    generate "$model" "$dir" "${name}_${method}_hess_" --method "$method" --steps 3 --precision "$precision" \
      --sens adjoint --hessian
    $cc $flags $optimise -c "$dir/${name}_${method}_hess_integrator.c" -o "$dir/obj/$name-$method-hess.o" ||
      fail "$cc $precision $name $method --hessian does not compile cleanly"
  done
  generate crane "$dir" crane_out_hess_ --method gl4 --steps 3 --precision "$precision" --sens adjoint --hessian \
    --output load:7 --output rates:0.01,0.1
  $cc $flags $optimise -c "$dir/crane_out_hess_integrator.c" -o "$dir/obj/crane-out-hess.o" ||
    fail "$cc $precision crane --hessian with output groups does not compile cleanly"
  # Profiling builds (--profile) declare the hooks they call; they link only with hooks, so not into "all".
  generate crane "$dir" crane_prof_ --method gl4 --steps 3 --precision "$precision" --profile
  generate pendulum "$dir" pendulum_prof_ --method radau5 --steps 3 --precision "$precision" --sens fd --profile
  for name in crane_prof pendulum_prof; do
    $cc $flags $optimise -c "$dir/${name}_integrator.c" -o "$dir/$name.o" ||
      fail "$cc $precision $name (--profile) does not compile cleanly"
  done
  # The driver (hosted code: printf promotes floats, so no -Wdouble-promotion),
  # linked with every integrator above into one program: distinct prefixes coexist.
  $cc ${flags/-Wdouble-promotion/} $optimise -c "$dir/crane_gl4_iftr_driver.c" -o "$dir/driver.o" || fail "$cc driver"
  if [[ $cc != g++ && $cc != clang++ && $level != syntax ]]; then
    $cc "$dir/driver.o" "$dir"/obj/*.o -lm -o "$dir/all" || fail "integrators do not link into one program"
  fi
  echo "ok: $cc $precision ${optimise} (crane, vanderpol, test models; the rest -fsyntax-only), 10 models (4 DAEs) x $(echo $METHODS | wc -w) methods"
}

cmd_symbols() {
  local dir="$WORK/symbols"
  rm -rf "$dir"
  for precision in double single; do
    local f=""
    [[ $precision == single ]] && f=f
    for model in crane vanderpol powerkite; do
      generate "$model" "$dir" "${model}_${precision}_" --precision "$precision" --method gl4
      gcc -std=c89 -O2 -c "$dir/${model}_${precision}_integrator.c" -o "$dir/$model-$precision.o"
      case $model in
        crane) allowed="sin$f cos$f sincos$f" ;;
        vanderpol) allowed="" ;;
        powerkite) allowed="sin$f cos$f sincos$f tan$f asin$f log$f sqrt$f" ;;
      esac
      while read -r sym; do
        [[ " $allowed " == *" $sym "* ]] || fail "$model $precision: undefined symbol '$sym' (allowed: $allowed)"
      done < <(nm -u "$dir/$model-$precision.o" | awk '{print $2}')
      while read -r sym; do
        [[ $sym == ${model}_${precision}_* ]] || fail "$model $precision: global symbol '$sym' lacks the prefix"
      done < <(nm -g --defined-only "$dir/$model-$precision.o" | awk '{print $3}')
    done
  done
  echo "ok: undefined symbols are libm only; every global symbol is prefixed"
}

cmd_structure() {
  local dir="$WORK/structure"
  rm -rf "$dir"
  for method in $METHODS; do
    for sens in ift-r none; do
      generate crane "$dir" "c_" --method "$method" --steps 4 --sens "$sens"
      local src="$dir/c_integrator.c"
      # The step loop is the only loop statement.
      local loops
      loops=$(grep -cE '\b(for|while|do)\b *[({]|\bgoto\b' "$src" || true)
      [[ $loops == 1 ]] || fail "$method/$sens: $loops loop statements"
      grep -q 'for (step = 0; step < C_STEPS; ++step)' "$src" || fail "$method/$sens: no step loop"
      # No allocation, no headers beyond our own and <math.h>.
      grep -E '^#include' "$src" | grep -vqE '"c_integrator.h"|<math.h>' && fail "$method/$sens: extra include"
      grep -qE '\b(malloc|calloc|realloc|free)\b' "$src" "$dir/c_integrator.h" && fail "$method/$sens: allocation"
      # Every division by a run-time value is a pivot reciprocal after its check or in the model.
      grep -E '= 1.0 / a\[' "$src" | grep -vq 'dinv' && fail "$method/$sens: unexpected division"
    done
  done
  # Continuous output adds one loop over a step's points per group with points inside steps.
  generate crane "$dir" "c_" --method gl4 --steps 3 --output load:7 --output rates:3
  loops=$(grep -cE '\b(for|while|do)\b *[({]|\bgoto\b' "$dir/c_integrator.c" || true)
  [[ $loops == 2 ]] || fail "continuous output: $loops loop statements, expected the step loop and one for load"
  # Single precision: f literals, float math, no double anywhere in the integrator.
  generate crane "$dir" "s_" --precision single --method gl4
  grep -qw double "$dir/s_integrator.c" "$dir/s_integrator.h" && fail "single precision mentions double"
  local unsuffixed
  unsuffixed=$(floating_literals "$dir/s_integrator.c" | grep -v 'f$' | head -3 || true)
  [[ -z $unsuffixed ]] || fail "single precision has literals without f: $unsuffixed"
  generate crane "$dir" "d_" --precision double --method gl4
  [[ -n $(floating_literals "$dir/d_integrator.c" | grep -v 'f$' | head -1) ]] || fail "literal check sees nothing"
  grep -q '#define S_SIN sinf' "$dir/s_integrator.c" || fail "single precision does not map SIN to sinf"
  grep -q 'float sinf(float);' "$dir/s_integrator.c" || fail "single precision does not declare sinf"
  echo "ok: one loop, no allocation, single precision is float throughout"
}

cmd_determinism() {
  local a="$WORK/det-a" b="$WORK/det-b"
  rm -rf "$a" "$b"
  local outputs
  for method in erk4 gl4 radau5; do
    outputs=()
    [[ $method != erk4 ]] && outputs=(--output load:7 --output rates:0.05,0.1)
    generate crane "$a" "crane_" --method "$method" --steps 3 --emit-driver "${outputs[@]}"
    mkdir -p "$b"
    (cd "$b" && cp "$MODELS/crane.irk" ./crane.irk && "$IRKGEN" crane.irk -o . --prefix crane_ \
      --method "$method" --steps 3 --emit-driver "${outputs[@]}")
    for f in crane_integrator.h crane_integrator.c crane_driver.c; do
      cmp -s "$a/$f" "$b/$f" || fail "$method: $f differs between runs"
    done
  done
  # Another machine: an empty environment with another locale, time zone and
  # umask, the model reached through a relative path with '..' in it.
  generate pendulum "$a" "pendulum_" --method gl4 --precision single --output forces:5
  rm -rf "$b" && mkdir -p "$b/sub" && cp "$MODELS/pendulum.irk" "$b/pendulum.irk"
  (cd "$b/sub" && umask 077 && env -i LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8 TZ=Asia/Tokyo "$IRKGEN" ../pendulum.irk -o . \
    --prefix pendulum_ --method gl4 --precision single --output forces:5)
  for f in pendulum_integrator.h pendulum_integrator.c; do
    cmp -s "$a/$f" "$b/sub/$f" || fail "pendulum: $f differs in another environment"
  done
  grep -q "irkgen 0.1.0" "$a/crane_integrator.h" || fail "header does not record the version"
  tr -s '\n ' '  ' < "$a/crane_integrator.h" |
    grep -q -- "from crane.irk; do not edit. Options: --method radau5 --horizon 0.1 --steps 3 --newton 2" ||
    fail "header does not record the options"
  echo "ok: byte-identical regeneration"
}

cmd_cli() {
  local dir="$WORK/cli"
  rm -rf "$dir"
  mkdir -p "$dir"
  # Captured first: grep -q stops reading at its match, and with pipefail the
  # SIGPIPE of a longer --help would fail the check.
  "$IRKGEN" --help > "$dir/help" || fail "--help exit code"
  grep -q "usage: irkgen MODEL.irk -o OUTDIR" "$dir/help" || fail "--help"
  "$IRKGEN" --version > "$dir/version" || fail "--version exit code"
  grep -qx "irkgen 0.1.0" "$dir/version" || fail "--version"
  set +e
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --method gl5 2> "$dir/err"; [[ $? == 2 ]] || fail "unknown method exit code"
  grep -q "unknown method 'gl5'" "$dir/err" || fail "unknown method message"
  "$IRKGEN" "$MODELS/crane.irk" 2> "$dir/err"; [[ $? == 2 ]] || fail "missing -o exit code"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --steps 0 2> "$dir/err"; [[ $? == 1 ]] || fail "--steps 0 exit code"
  grep -q -- "--steps must be between" "$dir/err" || fail "--steps message"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --prefix 9x 2> "$dir/err"; [[ $? == 2 ]] || fail "bad prefix exit code"
  printf 'state x\nder(x) = y\n' > "$dir/bad.irk"
  "$IRKGEN" "$dir/bad.irk" -o "$dir" 2> "$dir/err"; [[ $? == 1 ]] || fail "bad model exit code"
  grep -qx "$dir/bad.irk:2:10: error: unknown name 'y'" "$dir/err" || fail "bad model message: $(cat "$dir/err")"
  # -o creates the directory and its parents; a path through a file cannot be created.
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir/new/nested" 2> "$dir/err"; [[ $? == 0 ]] || fail "-o new dir: $(cat "$dir/err")"
  [[ -s $dir/new/nested/crane_integrator.c ]] || fail "-o did not create the directory"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir/bad.irk/sub" 2> "$dir/err"; [[ $? == 1 ]] || fail "uncreatable output"
  grep -q "cannot create the output directory $dir/bad.irk/sub" "$dir/err" || fail "uncreatable output message: $(cat "$dir/err")"
  # --const: arrays sized from the command line, recorded in the header; a const the model lacks is a usage error.
  "$IRKGEN" "$MODELS/chain.irk" -o "$dir" --const N=5 || fail "--const N=5"
  grep -q "#define CHAIN_NX 21 " "$dir/chain_integrator.h" || fail "--const N=5 does not give 21 states"
  tr -s '\n ' '  ' < "$dir/chain_integrator.h" > "$dir/header_line"
  grep -q -- "--const N=5" "$dir/header_line" || fail "header does not record --const"
  "$IRKGEN" "$MODELS/chain.irk" -o "$dir" --const M=5 2> "$dir/err"; [[ $? == 2 ]] || fail "--const M exit code"
  grep -q "the model has no top-level const 'M'" "$dir/err" || fail "--const M message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/chain.irk" -o "$dir" --const N 2> "$dir/err"; [[ $? == 2 ]] || fail "--const without ="
  # A constant Newton block (factorised at generation time) that is singular: 1 - h/2*20 = 0.
  printf 'state x\nconst k = 20\nder(x) = k*x\n' > "$dir/singular.irk"
  "$IRKGEN" "$dir/singular.irk" -o "$dir" --method gl2 2> "$dir/err"; [[ $? == 1 ]] || fail "singular block exit code"
  grep -q "block of {x} is singular at this step size" "$dir/err" || fail "singular block message: $(cat "$dir/err")"
  # A derivative that folds to NaN (d/dx 0^x = 0^x log 0) is refused at its equation, not printed as `nan`.
  printf 'state x\nder(x) = 0^x\n' > "$dir/nan.irk"
  "$IRKGEN" "$dir/nan.irk" -o "$dir" 2> "$dir/err"; [[ $? == 1 ]] || fail "NaN derivative exit code"
  grep -q "nan.irk:2:1: error: the derivative of this expression with respect to x contains the non-finite constant nan" \
    "$dir/err" || fail "NaN derivative message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/pendulum.irk" -o "$dir" --method erk4 2> "$dir/err"; [[ $? == 1 ]] || fail "erk on a DAE exit code"
  grep -q "pendulum.irk:10:11: error: the explicit method erk4 integrates explicit ODEs only" "$dir/err" ||
    fail "erk on a DAE message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/pendulum.irk" -o "$dir" --alg-init 0 2> "$dir/err"; [[ $? == 1 ]] || fail "--alg-init 0 exit code"
  # --sens adjoint: what it does not take yet is refused, naming what to use instead.
  "$IRKGEN" "$MODELS/pendulum.irk" -o "$dir" --sens adjoint --output forces:4 2> "$dir/err"; [[ $? == 1 ]] ||
    fail "adjoint output of z exit code"
  grep -q "does not take a group that reads algebraic states yet" "$dir/err" ||
    fail "adjoint output of z message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --sens adjoint --steps 100000000 2> "$dir/err"; [[ $? == 1 ]] ||
    fail "adjoint trajectory exit code"
  grep -q "use fewer steps per call" "$dir/err" || fail "adjoint trajectory message: $(cat "$dir/err")"
  # --hessian: the schemes and groups it does not take are refused, naming what to use;
  # with --sens adjoint it is the integrator of --sens ift-r.
  local refusal
  for refusal in "crane.irk --sens ift|use it with --sens ift-r or adjoint" \
      "pendulum.irk --output forces:4|--hessian does not take a group that reads algebraic states yet"; do
    # shellcheck disable=SC2086  # the options split into words
    "$IRKGEN" "$MODELS/"${refusal%%|*} -o "$dir" --hessian 2> "$dir/err"; [[ $? == 1 ]] ||
      fail "--hessian ${refusal%%|*} exit code"
    grep -qF -e "${refusal#*|}" "$dir/err" || fail "--hessian ${refusal%%|*} message: $(cat "$dir/err")"
  done
  mkdir -p "$dir/hess_iftr" "$dir/hess_adjoint"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir/hess_iftr" --hessian --sens ift-r || fail "--hessian --sens ift-r"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir/hess_adjoint" --hessian --sens adjoint || fail "--hessian --sens adjoint"
  diff -r "$dir/hess_iftr" "$dir/hess_adjoint" > /dev/null ||
    fail "--hessian with --sens adjoint is not the integrator of --sens ift-r"
  # Size limits: a malformed limit is a usage error, a model above it an error naming the option.
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --max-unknowns many 2> "$dir/err"; [[ $? == 2 ]] || fail "--max-unknowns many"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --method gl8 --max-unknowns 3 2> "$dir/err"; [[ $? == 1 ]] ||
    fail "--max-unknowns exit code"
  grep -q "gl8 on this model has 4 stages x 8 states = 32 unknowns per step, more than 4 times the limit of 3" \
    "$dir/err" && grep -q -- "--max-unknowns 32$" "$dir/err" || fail "--max-unknowns message: $(cat "$dir/err")"
  "$IRKGEN" "$TEST_MODELS/dense.irk" --const N=30 -o "$dir" --method gl6 2> "$dir/err"
  [[ $? == 1 ]] || fail "--max-unknowns block exit code"
  grep -q "gl6 on this model factorises a block of 90 unknowns at run time" "$dir/err" &&
    grep -q -- "--max-unknowns 90$" "$dir/err" || fail "--max-unknowns block message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --max-code-kb 5 2> "$dir/err"; [[ $? == 1 ]] || fail "--max-code-kb exit code"
  grep -q "the generated source would be about [0-9]* KB, above the limit of 5 KB" "$dir/err" ||
    fail "--max-code-kb message: $(cat "$dir/err")"
  # --output: malformed arguments are usage errors (2), requests the model cannot serve errors (1).
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --output load:0.2,0.1 2> "$dir/err"; [[ $? == 2 ]] || fail "--output order"
  grep -q "irkgen: error: --output 'load:0.2,0.1': the times must increase ('0.1' does not)" "$dir/err" ||
    fail "--output order message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --output load 2> "$dir/err"; [[ $? == 2 ]] || fail "--output without grid"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --output cable:4 2> "$dir/err"; [[ $? == 1 ]] || fail "--output unknown group"
  grep -q "the model has no output group 'cable' (its groups: load, rates)" "$dir/err" ||
    fail "--output unknown group message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --output load:0.5 2> "$dir/err"; [[ $? == 1 ]] || fail "--output beyond T"
  grep -q "is beyond the horizon" "$dir/err" || fail "--output beyond T message: $(cat "$dir/err")"
  "$IRKGEN" "$MODELS/crane.irk" -o "$dir" --method erk4 --output load:4 2> "$dir/err"; [[ $? == 1 ]] ||
    fail "--output with erk4"
  set -e
  echo "ok: CLI exit codes and messages"
}

cmd_driver() {
  local dir="$WORK/driver"
  rm -rf "$dir"
  generate crane "$dir" crane_ --emit-driver --steps 2
  gcc -std=c89 -O2 "$dir/crane_integrator.c" "$dir/crane_driver.c" -lm -o "$dir/driver"
  local out
  out=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2" | "$dir/driver")
  [[ $(sed -n 1p <<< "$out") == "status 0" ]] || fail "status line: $out"
  expect_row "$out" 2 x 8
  expect_row "$out" 3 dx 80
  # x_uT(T) = uT0 + T*duT exactly.
  sed -n 2p <<< "$out" | awk '{ if ($8 < 0.20999999 || $8 > 0.21000001) exit 1 }' || fail "uT(T) wrong"
  set +e
  echo "1 2 3" | "$dir/driver" 2> "$dir/err"; [[ $? == 2 ]] || fail "short input exit code"
  set -e
  grep -q "expected 11 numbers" "$dir/err" || fail "short input message"
  out=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0 0" | "$dir/driver" --bench 200)
  grep -qE '^us_per_call [0-9.e+-]+$' <<< "$out" || fail "bench output: $out"
  grep -qE '^us_per_step [0-9.e+-]+$' <<< "$out" || fail "bench output: $out"
  # A DAE: z0 after x0 on input, z and dz lines after x and dx.
  generate pendulum "$dir" pendulum_ --emit-driver --steps 5 --horizon 1
  gcc -std=c89 -O2 "$dir/pendulum_integrator.c" "$dir/pendulum_driver.c" -lm -o "$dir/dae_driver"
  out=$(echo "0  1 -5 1 0.1 -0.5 0.1  -1.5 -0.3 -0.3 -3 19  0" | "$dir/dae_driver")
  [[ $(sed -n 1p <<< "$out") == "status 0" ]] || fail "DAE status line: $out"
  expect_row "$out" 2 x 6
  expect_row "$out" 3 dx 42
  expect_row "$out" 4 z 5
  expect_row "$out" 5 dz 35
  # --sens adjoint: the seed after the inputs, an 'adj' line of NW numbers instead of 'dx'; the seed e_1
  # gives row 1 of dx.
  generate crane "$dir" crane_adj_ --emit-driver --steps 2 --sens adjoint
  gcc -std=c89 -O2 "$dir/crane_adj_integrator.c" "$dir/crane_adj_driver.c" -lm -o "$dir/adj_driver"
  local adj
  adj=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2  1 0 0 0 0 0 0 0" | "$dir/adj_driver")
  [[ $(sed -n 1p <<< "$adj") == "status 0" ]] || fail "adjoint status line: $adj"
  [[ $(sed -n 3p <<< "$adj" | awk '$1 == "adj" {print NF - 1}') == 10 ]] || fail "adj line: $adj"
  out=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2" | "$dir/driver")
  paste <(sed -n 3p <<< "$out" | tr ' ' '\n' | sed -n 2,11p) <(sed -n 3p <<< "$adj" | tr ' ' '\n' | sed -n 2,11p) |
    awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-12 * (1 + ($1 < 0 ? -$1 : $1))) exit 1 }' ||
    fail "adj with the seed e_1 is not row 1 of dx: $adj"
  set +e
  echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2" | "$dir/adj_driver" 2> "$dir/err"; [[ $? == 2 ]] ||
    fail "adjoint short input exit code"
  set -e
  grep -q "expected 19 numbers on stdin: t0, x0\[8\], u\[2\], p\[0\], lambda\[8\]" "$dir/err" ||
    fail "adjoint short input message: $(cat "$dir/err")"
  # --hessian: 'dx', then 'adj' and 'hess', the packed lower triangle of NW*(NW+1)/2 numbers.
  local hess
  hess=$(crane_driver "$dir" crane_hess_ "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2  1 0 0 0 0 0 0 0" \
    --sens adjoint --hessian)
  [[ $(sed -n 1p <<< "$hess") == "status 0" ]] || fail "hessian status: $hess"
  expect_row "$hess" 3 dx 80
  expect_row "$hess" 4 adj 10
  expect_row "$hess" 5 hess 55
  # Continuous output: 'y NAME' and 'dy NAME' per group after the rest.
  generate crane "$dir" crane_out_ --emit-driver --steps 2 --output load:7 --output rates:0.01,0.1
  gcc -std=c89 -O2 "$dir/crane_out_integrator.c" "$dir/crane_out_driver.c" -lm -o "$dir/out_driver"
  out=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2" | "$dir/out_driver")
  [[ $(sed -n 4p <<< "$out" | awk '$1 == "y" && $2 == "load" {print NF - 2}') == 14 ]] || fail "y load line: $out"
  [[ $(sed -n 5p <<< "$out" | awk '$1 == "dy" && $2 == "load" {print NF - 2}') == 140 ]] || fail "dy load line"
  [[ $(sed -n 6p <<< "$out" | awk '$1 == "y" && $2 == "rates" {print NF - 2}') == 4 ]] || fail "y rates line"
  [[ $(sed -n 7p <<< "$out" | awk '$1 == "dy" && $2 == "rates" {print NF - 2}') == 40 ]] || fail "dy rates line"
  # A profiling build (--profile): the same results, and the phases of a call with --bench.
  local plain
  plain=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2" | "$dir/driver")
  generate crane "$dir" crane_prof_ --emit-driver --steps 2 --profile
  gcc -std=c89 -O2 "$dir/crane_prof_integrator.c" "$dir/crane_prof_driver.c" -lm -o "$dir/prof_driver"
  out=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2" | "$dir/prof_driver")
  [[ $out == "$plain" ]] || fail "--profile changes the results: $out"
  out=$(echo "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0 0" | "$dir/prof_driver" --bench 200)
  for phase in lu solve jacobian rest; do
    grep -qE "^profile_${phase}_us_per_call [0-9.e+-]+$" <<< "$out" || fail "profile output: $out"
  done
  echo "ok: driver output"
}

cmd_split() {
  local dir="$WORK/split" bound
  rm -rf "$dir"
  local chain="0  0.333333333333333 0.666666666666667 0 0 0 0  0 0 0 0 0 0  1 0 0  0.1 -0.1 0.2"
  local pendulum="0  1 -5 1 0.1 -0.5 0.1  -1.5 -0.3 -0.3 -3 19  0"
  # -O0: split and unsplit code are compared at the same level, and unoptimised
  # builds of these large integrators take seconds instead of a minute.
  for spec in "chain:gl4:$chain" "pendulum:gl4:$pendulum"; do
    IFS=: read -r model method input <<< "$spec"
    # Strict: a part that reads only some of its function's parameters casts the others to void.
    for bound in 10000000 600 150 50; do
      generate "$model" "$dir/$bound" s_ --method "$method" --steps 3 --max-function-lines "$bound" --emit-driver
      gcc $STRICT_C -O0 "$dir/$bound"/*.c -lm -o "$dir/$bound/driver"
      "$dir/$bound/driver" <<< "$input" > "$dir/$bound.out"
      grep -qx "status 0" "$dir/$bound.out" || fail "$model $method --max-function-lines $bound: $(head -1 "$dir/$bound.out")"
      cmp -s "$dir/$bound.out" "$dir/10000000.out" || fail "$model $method: results differ at --max-function-lines $bound"
    done
    grep -q "_part2(" "$dir/150/s_integrator.c" || fail "$model $method: nothing was split at 150 lines"
    # Functions (a '{' at column 0 to its '}') stay near the bound: only one column or one direction is indivisible.
    local longest
    longest=$(awk '/^\{/ { start = NR } /^\}/ && start { if (NR - start > m) m = NR - start; start = 0 } END { print m }' \
      "$dir/600/s_integrator.c")
    [[ $longest -le 1200 ]] || fail "$model $method: a function of $longest lines at --max-function-lines 600"
  done
  echo "ok: split functions give bit-identical results"
}

cmd_valgrind() {
  local dir="$WORK/valgrind" method input
  rm -rf "$dir"
  mkdir -p "$dir"
  local crane="0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2"
  local pendulum="0  1 -5 1 0.1 -0.5 0.1  -1.5 -0.3 -0.3 -3 19  0"
  run_memcheck() {  # NAME INPUT: compile the driver in $dir/NAME and run it under memcheck
    gcc -std=c89 -O0 -g "$dir/$1"/*.c -lm -o "$dir/$1/driver"  # -O0: exact origins, fast to compile
    valgrind --quiet --error-exitcode=3 --leak-check=full --track-origins=yes "$dir/$1/driver" <<< "$2" \
      > "$dir/$1/out" 2> "$dir/$1/valgrind" || fail "$1: memcheck: $(head -20 "$dir/$1/valgrind")"
    grep -qx "status 0" "$dir/$1/out" || fail "$1: status $(head -1 "$dir/$1/out")"
  }
  for method in $METHODS; do
    generate crane "$dir/crane_$method" crane_ --method "$method" --steps 3 --emit-driver
    run_memcheck "crane_$method" "$crane"
    # The DAE with one method per family and stage count class (the emitters' DAE paths); the crane has them all.
    [[ $method =~ ^(gl2|gl4|radau1|radau5)$ ]] || continue
    generate pendulum "$dir/pendulum_$method" pendulum_ --method "$method" --steps 3 --horizon 0.3 --emit-driver \
      --output forces:5
    run_memcheck "pendulum_$method" "$pendulum"
  done
  generate crane "$dir/crane_nosens" crane_ --sens none --steps 3 --emit-driver --output load:7
  run_memcheck crane_nosens "$crane"
  echo "ok: memcheck clean for every method on the crane, gl2 gl4 radau1 radau5 on the pendulum"
}

cmd=$1
shift
"cmd_$cmd" "$@"
