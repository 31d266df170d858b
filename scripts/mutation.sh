#!/usr/bin/env bash
# Mutation testing of the core modules with mutmut 3 (not in CI: it takes tens of minutes).
#
#   bash scripts/mutation.sh                      # kernel value_iteration gridworld quiz
#   bash scripts/mutation.sh kernel gridworld     # some of them
#
# Each module runs on its own, in a scratch copy of src/ and tests/ (under MUTATION_DIR,
# default /tmp/rewardlab-mutation): only that module is mutated and only the fast tests
# that reach it run (the table below), with numba off (NUMBA_DISABLE_JIT=1) so the kernel's
# Python source is what runs, MUTATION_CHILDREN mutants at a time (default 1: the machine is
# shared). The settings every module shares are [tool.mutmut] in pyproject.toml; the script
# adds each module's only_mutate and pytest_add_cli_args_test_selection to the copy's.
#
# It ends with a table: module | mutants | killed (and how many of those by timeout) |
# survived | score | score without the no-change mutants, which
# scripts/mutation-equivalent.txt lists with the mutated line and a reason each (a listed
# mutant whose line no longer matches is reported, not subtracted). The other survivors
# are listed after it, their diffs in MUTATION_DIR/<module>/survivors.diff. PYTHON picks
# the interpreter (default .venv/bin/python). About 12 minutes with MUTATION_CHILDREN=2,
# twice that with 1, on this 2-core machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
python="${PYTHON:-$root/.venv/bin/python}"
children="${MUTATION_CHILDREN:-1}"
base="${MUTATION_DIR:-${TMPDIR:-/tmp}/rewardlab-mutation}"

# module | file | tests (fast ones that reach it; paths that do not exist are left out)
declare -A FILE=(
    [kernel]=src/rewardlab/engine/kernel.py
    [value_iteration]=src/rewardlab/planning/value_iteration.py
    [gridworld]=src/rewardlab/envs/gridworld.py
    [quiz]=src/rewardlab/lessons/quiz.py
)
declare -A TESTS=(
    # Left out: with numba off the parity tests compare the mutant with itself; a fresh
    # process imports the installed source, not the mutant; saving a run tests no kernel.
    [kernel]="tests/engine tests/agents
        --deselect=tests/engine/test_parity.py::test_python_and_numba_give_identical_bytes
        --deselect=tests/engine/test_backends.py::test_compile_time_is_not_training_time
        --deselect=tests/engine/test_backends.py::test_a_large_job_runs_on_numba
        --deselect=tests/agents/test_learners.py::test_a_gymnasium_run_keeps_its_model"
    [value_iteration]="tests/planning"
    [gridworld]="tests/envs tests/planning"
    # test_a_mixed_attempt_scores_exactly types into the CLI in a pseudo-terminal: another
    # process, which imports the installed source, not the mutant.
    [quiz]="tests/lessons/test_quiz.py tests/cli/test_quiz.py
        --deselect=tests/cli/test_quiz.py::test_a_mixed_attempt_scores_exactly"
)

if [[ $# -eq 0 ]]; then
    set -- kernel value_iteration gridworld quiz
fi
for module in "$@"; do
    if [[ -z "${FILE[$module]:-}" ]]; then
        echo "unknown module '$module'; choose from: ${!FILE[*]}" >&2
        exit 2
    fi
done
"$python" -c "import mutmut" 2>/dev/null || {
    echo "mutmut is not installed in $python: pip install 'mutmut>=3.8' (the dev extra has it)" >&2
    exit 2
}

started_all=$SECONDS
for module in "$@"; do
    work="$base/$module"
    rm -rf "$work"
    mkdir -p "$work"
    cp -r "$root/src" "$root/tests" "$root/pyproject.toml" "$work/"
    find "$work" -name __pycache__ -prune -exec rm -rf {} +
    selection=()
    for word in ${TESTS[$module]}; do
        if [[ "$word" == -* || -e "$root/${word%%::*}" ]]; then
            selection+=("$word")
        fi
    done
    "$python" "$root/scripts/mutation_report.py" configure "$work/pyproject.toml" \
        "${FILE[$module]}" "${selection[@]}"
    echo "== $module: mutating ${FILE[$module]} with ${selection[*]}"
    started=$SECONDS
    status=0
    (cd "$work" && env -u PYTHONPATH NUMBA_DISABLE_JIT=1 \
        "$python" -m mutmut run --max-children "$children" >"$work/mutmut.log" 2>&1) || status=$?
    echo "$((SECONDS - started))" >"$work/seconds"
    if [[ $status -ne 0 ]]; then
        echo "   mutmut exited $status; the end of $work/mutmut.log:" >&2
        tail -20 "$work/mutmut.log" >&2
    fi
    echo "   $((SECONDS - started)) s"
done
echo "== all: $((SECONDS - started_all)) s"
"$python" "$root/scripts/mutation_report.py" table "$base" \
    "$root/scripts/mutation-equivalent.txt" "$@"
