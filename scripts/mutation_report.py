"""The Python half of scripts/mutation.sh: set up one module's mutmut run, then the table.

    mutation_report.py configure PYPROJECT FILE TEST...   # one module's settings into a copy
    mutation_report.py table BASE EQUIVALENT MODULE...     # the score table of finished runs

``configure`` replaces ``only_mutate`` and ``pytest_add_cli_args_test_selection`` in the
``[tool.mutmut]`` table of a scratch copy of pyproject.toml (the rest is left as it is).

``table`` reads each run's ``mutants/**/*.meta`` (mutmut's own record of every mutant's
exit code) and the list of mutants that change no behaviour: lines ``NAME | LINE | REASON``
where LINE is the mutated line as ``mutmut show NAME`` prints it after ``+``. An entry is
subtracted only while that mutant still exists, still has that line and survived; the
others are reported, so a renumbering after an edit cannot subtract the wrong mutant.
"""

from __future__ import annotations

import json
import os
import re
import sys
from collections import Counter
from pathlib import Path

KILLED = {"killed", "timeout", "caught by type check"}


def configure(pyproject: Path, file: str, tests: list[str]) -> None:
    text = pyproject.read_text(encoding="utf-8")
    head, found, rest = text.partition("\n[tool.mutmut]\n")
    if not found:
        raise SystemExit(f"{pyproject} has no [tool.mutmut] table")
    body, next_table, tail = rest.partition("\n[")
    # Drop the two keys (each may run over several lines, up to its closing bracket).
    for key in ("only_mutate", "pytest_add_cli_args_test_selection"):
        body = re.sub(rf"(?ms)^{key}\s*=\s*\[.*?\]\s*$\n?", "", body)
    ours = f"only_mutate = {json.dumps([file])}\n"
    ours += f"pytest_add_cli_args_test_selection = {json.dumps(tests)}\n"
    pyproject.write_text(head + found + ours + body + next_table + tail, encoding="utf-8")


def load_equivalent(path: Path) -> dict[str, tuple[str, str]]:
    listed: dict[str, tuple[str, str]] = {}
    for number, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        name, sep, rest = line.partition(" | ")
        code, sep2, reason = rest.rpartition(" | ")
        if not (sep and sep2 and code and reason):
            raise SystemExit(f"{path}:{number}: expected 'NAME | LINE | REASON'")
        listed[name.strip()] = (code.strip(), reason.strip())
    return listed


def mutated_lines(work: Path, name: str, source: str) -> list[str]:
    """The ``+`` lines of ``mutmut show NAME`` (run in the module's scratch copy)."""
    from mutmut.configuration import reset_config
    from mutmut.mutation.diff_apply import get_diff_for_mutant

    here = Path.cwd()
    os.chdir(work)
    try:
        reset_config()
        diff = get_diff_for_mutant(name, path=source)
    finally:
        os.chdir(here)
    return [
        line[1:].strip()
        for line in diff.splitlines()
        if line.startswith("+") and not line.startswith("+++")
    ]


def table(base: Path, equivalent_path: Path, modules: list[str]) -> int:
    from mutmut.stats import status_by_exit_code

    equivalent = load_equivalent(equivalent_path) if equivalent_path.exists() else {}
    rows = []
    survivors: list[tuple[str, str, str]] = []
    problems: list[str] = []
    used: set[str] = set()
    prefixes: list[str] = []
    for module in modules:
        work = base / module
        metas = sorted((work / "mutants").rglob("*.py.meta"))
        for meta in metas:
            dotted = str(meta.relative_to(work / "mutants" / "src"))[: -len(".py.meta")]
            prefixes.append(dotted.replace("/", ".") + ".")
        if not metas:
            rows.append((module, None))
            continue
        counts: Counter[str] = Counter()
        no_change = 0
        seconds = (work / "seconds").read_text().strip() if (work / "seconds").exists() else "?"
        for meta in metas:
            source = str(meta.relative_to(work / "mutants"))[: -len(".meta")]
            exit_codes = json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"]
            for name, code in sorted(exit_codes.items(), key=lambda item: _natural(item[0])):
                status = status_by_exit_code[code]
                counts["killed" if status in KILLED else "survived"] += 1
                counts["timeout"] += status == "timeout"
                if name in equivalent:
                    used.add(name)
                    line, _reason = equivalent[name]
                    if status in KILLED:
                        problems.append(f"{name} is listed as changing nothing, but was {status}")
                    elif line not in mutated_lines(work, name, source):
                        problems.append(f"{name} no longer mutates to `{line}`: not subtracted")
                        survivors.append((module, name, status))
                    else:
                        no_change += 1
                elif status not in KILLED:
                    survivors.append((module, name, status))
        _write_survivor_diffs(work, [s for s in survivors if s[0] == module], metas)
        numbers = (counts["killed"], counts["timeout"], counts["survived"], no_change, seconds)
        rows.append((module, numbers))
    _print_table(rows)
    for name in sorted(set(equivalent) - used):
        if any(name.startswith(prefix) for prefix in prefixes):
            problems.append(f"{name} is listed but is no mutant of this run")
    if survivors:
        print("\nSurvivors (each one's diff is in MUTATION_DIR/<module>/survivors.diff):")
        for module, name, status in survivors:
            print(f"  {module:16} {name}  [{status}]")
    if problems:
        print("\nscripts/mutation-equivalent.txt needs a look:")
        for problem in problems:
            print(f"  {problem}")
    return 0


def _write_survivor_diffs(
    work: Path, survivors: list[tuple[str, str, str]], metas: list[Path]
) -> None:
    from mutmut.configuration import reset_config
    from mutmut.mutation.diff_apply import get_diff_for_mutant

    sources = [str(meta.relative_to(work / "mutants"))[: -len(".meta")] for meta in metas]
    here = Path.cwd()
    os.chdir(work)
    try:
        reset_config()
        with open("survivors.diff", "w", encoding="utf-8") as out:
            for _module, name, status in survivors:
                for source in sources:
                    try:
                        diff = get_diff_for_mutant(name, path=source)
                    except Exception:  # the mutant is in another of the run's files
                        continue
                    out.write(f"# {name}: {status}\n{diff}\n\n")
                    break
    finally:
        os.chdir(here)


def _natural(name: str) -> tuple[str, int]:
    stem, _, number = name.rpartition("_")
    return (stem, int(number)) if number.isdigit() else (name, 0)


def _print_table(rows: list[tuple[str, tuple[int, int, int, int, str] | None]]) -> None:
    header = (
        "module",
        "mutants",
        "killed",
        "of which timeouts",
        "survived",
        "score",
        "no-change",
        "score without no-change",
        "seconds",
    )
    lines = [header]
    for module, numbers in rows:
        if numbers is None:
            lines.append((module, "-", "-", "-", "-", "not run", "-", "-", "-"))
            continue
        killed, timeouts, survived, no_change, seconds = numbers
        total = killed + survived
        lines.append(
            (
                module,
                str(total),
                str(killed),
                str(timeouts),
                str(survived),
                _percent(killed, total),
                str(no_change),
                _percent(killed, total - no_change),
                seconds,
            )
        )
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    for index, line in enumerate(lines):
        cells = (cell.ljust(width) for cell, width in zip(line, widths, strict=True))
        print("| " + " | ".join(cells) + " |")
        if index == 0:
            print("|" + "|".join("-" * (width + 2) for width in widths) + "|")


def _percent(part: int, whole: int) -> str:
    return f"{100 * part / whole:.1f} %" if whole else "-"


def main(argv: list[str]) -> int:
    if len(argv) >= 3 and argv[0] == "configure":
        configure(Path(argv[1]), argv[2], argv[3:])
        return 0
    if len(argv) >= 3 and argv[0] == "table":
        return table(Path(argv[1]), Path(argv[2]), argv[3:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
