"""Every example of README.md and docs/*.md runs as written, prints no
warning, and prints the numbers the text quotes.

The examples are taken from the documents at test time, never copied here:
each fenced code block is one of

- an example to run: ```python (run by the venv's python as a script, in a
  fresh folder whose entries are links to the repository's, so that
  `target/fmu/...`, `scripts/`, `systems/` resolve as from the repository
  root and what the example writes stays in the folder), or ```sh / ```bash
  (each command run by bash from the repository root, as the documents say,
  and a command that several documents give only once; what the commands
  write goes to `results/` and `target/`, which git ignores). A block
  without an info string whose every line is a `cargo xtask` or
  `.venv/bin/python` command is run as ```sh;
- ```output: what the example above it prints. Each of its lines must be
  printed, in order; `...` stands for any text (a time, a path) and a line
  of only `...` for any lines; a number must equal the printed one within
  half a unit of its last digit;
- anything else (```text, ```toml, an equation, a tree of files, or a code
  block preceded by `<!-- not run: reason -->`) is not run: the examples a
  document marks so are listed by name with their reasons
  (test_what_is_not_run_says_why, `-s` shows them), so that nothing is left
  out unseen.

A run must exit with 0 and print no warning: every line of its output that
says "warning", "missing input", "Traceback", "[error]" or "Error:" must be
one its ```output listing shows, so that a master's known messages are
documented where the example is (such a listed line may be printed anywhere
in the output: a C library's lines and Python's reach a pipe in the order
their buffers are flushed)."""

import dataclasses
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PYTHON = ROOT / ".venv" / "bin" / "python"
RUN = {"python": "python", "sh": "sh", "bash": "sh"}
COMMANDS = ("cargo xtask ", ".venv/bin/python ")
NOT_RUN = re.compile(r"<!--\s*not run:\s*(.*?)\s*-->", re.S)
FENCE = re.compile(r"^(\s*)(```+)\s*([\w+-]*)")
WARNING = re.compile(r"warning|missing input|traceback|\[error\]|error:", re.I)
NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
TIMEOUT = 600  # s, per command; the whole file takes about 75 s on a busy 2-core machine


@dataclasses.dataclass
class Block:
    document: pathlib.Path
    line: int  # of the opening fence, from 1
    info: str
    code: str
    not_run: str | None = None  # the reason, for a block that is not run
    output: list | None = None  # the lines of the ```output listing after it

    @property
    def name(self):
        first = next((line.strip() for line in self.code.splitlines() if line.strip()), "")
        return f"{self.document.relative_to(ROOT)}:{self.line} {first[:50]}"

    @property
    def kind(self):
        if self.info in RUN:
            return RUN[self.info]
        lines = [line.strip() for line in self.code.splitlines() if line.strip()]
        if not self.info and lines and all(line.startswith(COMMANDS) for line in lines):
            return "sh"
        return None


def fenced_blocks(document):
    """The fenced code blocks of a Markdown file, with the `<!-- not run -->`
    comment on the lines right above each, and each ```output listing
    attached to the example before it."""
    lines = document.read_text().splitlines()
    blocks, i = [], 0
    while i < len(lines):
        fence = FENCE.match(lines[i])
        if not fence:
            i += 1
            continue
        indent, ticks, info = fence.groups()
        start, body = i, []
        i += 1
        while i < len(lines) and not lines[i].strip().startswith(ticks):
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        i += 1
        above = start - 1
        while above >= 0 and not lines[above].strip():
            above -= 1
        comment = ""
        if above >= 0 and lines[above].strip().endswith("-->"):
            first = above
            while first > 0 and "<!--" not in lines[first]:
                first -= 1
            comment = "\n".join(lines[first:above + 1])
        marker = NOT_RUN.search(comment)
        block = Block(document, start + 1, info, "\n".join(body) + "\n",
                      not_run=" ".join(marker.group(1).split()) if marker else None)
        if info == "output":
            assert blocks and blocks[-1].kind and blocks[-1].output is None, \
                f"{block.name}: an ```output listing follows no example to run"
            blocks[-1].output = body
            continue
        blocks.append(block)
    return blocks


BLOCKS = [block for document in DOCUMENTS for block in fenced_blocks(document)]


def skip_reason(block):
    if block.not_run is not None:
        return f"{block.name}: not run: {block.not_run}"
    if block.kind is None:
        what = f"```{block.info}" if block.info else "no info string, and not only commands"
        return f"{block.name}: not run: {what} (not an example to run)"
    return None


def _spaced(line):
    """`line` as a regular expression: runs of spaces match any spaces,
    `...` any text, a number any number (captured)."""
    out = ""
    for part in re.split(r"(\.\.\.|\s+|" + NUMBER.pattern + r")", line):
        if not part:
            continue
        if part == "...":
            out += ".*?"
        elif part.isspace():
            out += r"\s+"
        elif NUMBER.fullmatch(part):
            out += "(" + NUMBER.pattern + ")"
        else:
            out += re.escape(part)
    return out


def quoted_numbers(line):
    return [p for p in re.split(r"(\.\.\.|\s+|" + NUMBER.pattern + r")", line.strip())
            if p and NUMBER.fullmatch(p)]


def agrees(printed, quoted):
    """The printed number equals the quoted one within half a unit of the
    quoted one's last digit."""
    mantissa = quoted.lower().split("e")[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exponent = int(quoted.lower().split("e")[1]) if "e" in quoted.lower() else 0
    tolerance = 0.5 * 10.0 ** (exponent - decimals)
    return abs(float(printed) - float(quoted)) <= tolerance * (1 + 1e-9)


def matches(line, listed):
    """Whether an output line is the listed line (numbers within their
    printed digits)."""
    found = re.fullmatch(r"\s*" + _spaced(listed.strip()) + r"\s*", line)
    return bool(found) and all(agrees(p, q) for p, q in zip(found.groups(), quoted_numbers(listed)))


def check_output(block, printed):
    lines = [line for line in re.split(r"[\r\n]+", printed) if line.strip()]
    listing = [line for line in block.output or [] if line.strip() and line.strip() != "..."]
    # Every listed message of a library, anywhere (a C library's output and
    # Python's reach a pipe in the order their buffers are flushed).
    for listed in filter(WARNING.search, listing):
        assert any(matches(line, listed) for line in lines), \
            f"{block.name}: does not print\n  {listed}\n--- it printed:\n{printed[-6000:]}"
    # Every other listed line, in order.
    at = 0
    for listed in [line for line in listing if not WARNING.search(line)]:
        while at < len(lines) and not matches(lines[at], listed):
            at += 1
        assert at < len(lines), (f"{block.name}: does not print (after the lines before it)\n  {listed}\n"
                                 f"--- it printed:\n{printed[-6000:]}")
        at += 1
    # No warning that the listing does not show.
    unlisted = [line for line in lines if WARNING.search(line) and not any(matches(line, l) for l in listing)]
    assert not unlisted, f"{block.name}: prints warnings:\n" + "\n".join(unlisted[:20])


def example_folder(tmp_path):
    """A fresh folder that reads like the repository root: a link to each of
    its entries but results/ (and git's own)."""
    folder = tmp_path / "example"
    folder.mkdir()
    for entry in ROOT.iterdir():
        if entry.name not in {".git", "results"}:
            (folder / entry.name).symlink_to(entry)
    return folder


_ran = {}  # the output of each command run: a command of several documents runs once


def execute(command, cwd, env, name):
    done = subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=TIMEOUT)
    assert done.returncode == 0, f"{name}: exit status {done.returncode}\n{done.stdout[-6000:]}"
    return done.stdout


def run(block, tmp_path):
    """What the example prints, standard output and error together."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    cargo = os.environ.get("CARGO")
    if cargo:  # as `cargo xtask test` runs the tests
        env["PATH"] = f"{pathlib.Path(cargo).parent}{os.pathsep}{env.get('PATH', '')}"
    if block.kind == "python":
        work = example_folder(tmp_path)
        (work / "example.py").write_text(block.code)
        python = str(PYTHON if PYTHON.exists() else sys.executable)
        return execute([python, "example.py"], work, env, block.name)
    # A shell block: its commands one after the other, from the repository root.
    printed = ""
    for line in block.code.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if line not in _ran:
            _ran[line] = execute(["bash", "-e", "-o", "pipefail", "-c", line], ROOT, env, f"{block.name}: {line}")
        printed += _ran[line]
    return printed


RUNNABLE = [block for block in BLOCKS if skip_reason(block) is None]


@pytest.mark.parametrize("block", RUNNABLE, ids=[b.name for b in RUNNABLE])
def test_example_runs_as_written(block, tmp_path):
    check_output(block, run(block, tmp_path))


def test_what_is_not_run_says_why():
    """Every block of a language that runs (python, sh, bash) but is not run
    carries its reason in the document (`<!-- not run: ... -->`); the list
    is printed."""
    unmarked = [b.name for b in BLOCKS if b.info in ("python", "sh", "bash") and skip_reason(b)
                and b.not_run is None]
    assert unmarked == [], f"examples neither run nor marked with why: {unmarked}"
    for block in BLOCKS:
        if skip_reason(block):
            print(skip_reason(block))


def test_the_documents_have_examples_to_run():
    """The examples the README promises are among them: one through fmpy,
    a coupled system and a study."""
    readme = [b for b in BLOCKS if b.document.name == "README.md" and skip_reason(b) is None]
    code = "\n".join(b.code for b in readme)
    assert "simulate_fmu" in code and "closed_loop" in code and "sweep" in code
    assert all(b.output for b in readme), "each README example shows what it prints"


@pytest.mark.parametrize("listed, printed, agree", [
    ("0.0019 m", "0.0019 m", True),
    ("0.0019 m", "0.001851 m", True),
    ("0.0019 m", "0.0018 m", False),
    ("x = 1.0002 m", "x = 1.00016487 m", True),
    ("... through libcosim: 30.000 s in ... s", "/a/b.ssp through libcosim: 30.000 s in 5.9 s", True),
    ("played x1.9", "played x2.1", False),
    ("300 frames", "299 frames", False),
])
def test_an_output_listing_matches_within_its_printed_digits(listed, printed, agree):
    assert matches(printed, listed) == agree


def test_linearize_help_prints_its_usage():
    """`scripts/linearize.py --help` prints the usage; it took `--help` for
    the FMU's path."""
    done = subprocess.run([sys.executable, "scripts/linearize.py", "--help"], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("usage: linearize.py") and "fmu" in done.stdout


@pytest.mark.parametrize("workers, words", [(1, "on 1 worker in"), (2, "on 2 workers in")])
def test_the_study_script_counts_its_workers_in_words(monkeypatch, capsys, workers, words):
    """scripts/study.py says "on 1 worker", not "on 1 workers"."""
    import pyarrow as pa
    sys.path.insert(0, str(ROOT / "scripts"))
    import study

    table = pa.table({"success": [True, True], "status": ["ok", "ok"]})
    timing = {"flights": 2, "workers": workers, "wall_seconds": 1.0}
    monkeypatch.setattr(study, "run_study", lambda *args, **kwargs: (table, timing))
    monkeypatch.setattr(sys, "argv", ["study.py", "studies/rotor_loss_dispersion.toml"])
    study.main()
    assert words in capsys.readouterr().out
