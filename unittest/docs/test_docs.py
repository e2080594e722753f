"""The documentation against the repository: every relative link in README.md, doc/
and the examples' READMEs leads to a file that exists; every repository path that the
pages cite, and every file that an example's README names (inputs, data files, logs in
its commands and in backticks), is in the repository; each tool's --help gives every
option with a help text; no page refers to files outside the repository; every test a
page names (`test_NAME`: a test function or a test file) exists."""

import argparse
import glob
import importlib
import os
import re
import subprocess
import sys

import pytest

# paths outside the repository that no page may send a user to (the team's own notes);
# joined here so that this file does not name them itself
OUTSIDE = ("../" + "shared", "shared" + "/spec")

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("ASPHTRIBO_SOURCE") or os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(SRC, "tools")
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)


def rel(path):
    return os.path.relpath(path, SRC)


def pages():
    """README.md, doc/*.md and every README.md under examples/."""
    found = [os.path.join(SRC, "README.md")] + sorted(glob.glob(os.path.join(SRC, "doc", "*.md")))
    found += sorted(glob.glob(os.path.join(SRC, "examples", "**", "README.md"), recursive=True))
    return [p for p in found if os.path.isfile(p)]


def example_readmes():
    return sorted(glob.glob(os.path.join(SRC, "examples", "**", "README.md"), recursive=True))


def repo_files():
    """Every file in the repository (git's list when this is a checkout, else a walk)."""
    p = subprocess.run(["git", "ls-files"], cwd=SRC, capture_output=True, text=True)
    if p.returncode == 0 and p.stdout.strip():
        files = p.stdout.split("\n")
    else:
        files = [os.path.relpath(os.path.join(r, f), SRC) for r, _, fs in os.walk(SRC)
                 for f in fs]
    return {f for f in files if f}


def lines_of(path):
    """(line number, text, in a code block) for each line of a Markdown page."""
    out, fenced = [], False
    with open(path, errors="replace") as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if line.lstrip().startswith("```"):
                fenced = not fenced
                continue
            out.append((n, line, fenced or line.startswith("    ") or line.startswith("\t")))
    return out


# ------------------------------------------------------------------------ links

LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFLINK = re.compile(r"^\s*\[[^\]]+\]:\s*(\S+)")
SRCATTR = re.compile(r"""\b(?:src|href)\s*=\s*["']([^"']+)["']""")


def relative_links(path):
    for n, line, code in lines_of(path):
        if code:
            continue
        line = re.sub(r"`[^`]*`", "", line)       # code spans are not links
        targets = LINK.findall(line) + SRCATTR.findall(line)
        m = REFLINK.match(line)
        if m:
            targets.append(m.group(1))
        for t in targets:
            if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", t) or t.startswith("#"):
                continue                           # http:, mailto:, anchors
            yield n, t


@pytest.mark.parametrize("page", [rel(p) for p in pages()])
def test_relative_links_resolve(page):
    path = os.path.join(SRC, page)
    bad = []
    for n, t in relative_links(path):
        target = os.path.normpath(os.path.join(os.path.dirname(path), t.split("#")[0]))
        if not os.path.exists(target):
            bad.append("%s:%d: %s" % (page, n, t))
        elif not os.path.realpath(target).startswith(os.path.realpath(SRC) + os.sep):
            bad.append("%s:%d: %s (outside the repository)" % (page, n, t))
    assert not bad, "links to nothing:\n" + "\n".join(bad)


def test_the_link_check_finds_a_broken_link(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("[ok](p.md) [gone](nothere.md#x) ![img](img/x.png) [web](https://x.org)\n"
                    "`[code](not-a-link.md)`\n\n    [in code](neither.md)\n[r]: ref.md\n")
    assert [t for _, t in relative_links(str(page))] == ["p.md", "nothere.md#x", "img/x.png",
                                                         "ref.md"]


# ---------------------------------------------------------------- cited paths

EXT = ("data", "groups", "csv", "md", "py", "sh", "asph", "png", "txt", "json", "in", "cpp",
       "h", "cmake", "cff", "xz", "cfg")
# a file name: NAME.EXT, in.NAME, log.NAME, with an optional relative directory
FILE = re.compile(r"^(?:\.{1,2}/|[\w.+-]+/)*[\w][\w.+-]*\.(?:%s)$|"
                  r"^(?:\.{1,2}/|[\w.+-]+/)*(?:in|log)\.[\w.+-]+$" % "|".join(EXT))
OUTPUT_OPTS = ("-o", "--output", "-log", "--csv", "--info", "--groups", "--logdir", ">")
NAMES_IN_CAPITALS = ("README", "LICENSE", "CHANGELOG", "CITATION")


def placeholder(name):
    """DIR/bin/x, FILE.json, OUT.logs/...: a part in capitals stands for the user's name."""
    return any(re.match(r"^[A-Z][A-Z0-9_]*$", part.split(".")[0])
               and part.split(".")[0] not in NAMES_IN_CAPITALS for part in name.split("/"))


def _words(text):
    return [w.strip("'\",;:()[]") for w in text.split()]


def named_files(path):
    """(line, name, in code) for each file name in backticks or in a code line, and
    the set of names (or patterns) that the page's commands write."""
    names, outputs, patterns = [], set(), []
    lmp_runs = False
    for n, line, code in lines_of(path):
        chunks = [line] if code else re.findall(r"`([^`]+)`", line)
        for c in chunks:
            raw = c.split()
            words = _words(c)
            if code and ("lmp_asph" in words or "lmp" in words):
                lmp_runs = True
            for i, w in enumerate(words):
                prev = raw[i - 1] if i else ""
                if prev in OUTPUT_OPTS:
                    if "$" in w:     # -log log.o_$1_$2: every name of that form
                        patterns.append(re.compile(
                            "^" + re.sub(r"\\\$(\\\{\w+\\\}|\w+)", r"[^/\\s]+", re.escape(w)) + "$"))
                    else:
                        outputs.add(w)
                        if w.endswith(".data"):
                            outputs.add(w[:-5] + ".groups")
                    continue
                if any(s in w for s in ("$", "*", "<", "...")):
                    continue
                if FILE.match(w) and not placeholder(w):
                    names.append((n, w, code))
    if lmp_runs:
        outputs.add("log.lammps")         # LAMMPS' own log of a run
    # build/...: what the build writes (build/asphtribo-env.sh, build/lmp_asph)
    return [(n, w, code) for n, w, code in names
            if w not in outputs and not any(p.match(w) for p in patterns)
            and not re.match(r"^(\.\./)*build(-[\w.]+)?/", w)]


def exists_in_repo(name, folder, files):
    for base in (folder, SRC):
        if os.path.exists(os.path.normpath(os.path.join(base, name))):
            return True
    tail = "/" + os.path.normpath(name).lstrip("./")
    return any(("/" + f).endswith(tail) for f in files)


@pytest.mark.parametrize("readme", [rel(p) for p in example_readmes()])
def test_every_file_an_example_names_exists(readme):
    path = os.path.join(SRC, readme)
    files = repo_files()
    bad = ["%s:%d: %s" % (readme, n, w) for n, w, _ in named_files(path)
           if not exists_in_repo(w, os.path.dirname(path), files)]
    assert not bad, "named but not in the repository:\n" + "\n".join(bad)


@pytest.mark.parametrize("readme", [rel(p) for p in example_readmes()])
def test_the_folders_an_example_cds_into_exist(readme):
    path = os.path.join(SRC, readme)
    bad = []
    for n, line, code in lines_of(path):
        m = re.match(r"^\s*cd\s+(\S+)\s*$", line) if code else None
        if m and "$" not in m.group(1) and not any(
                os.path.isdir(os.path.join(b, m.group(1))) for b in (SRC, os.path.dirname(path))):
            bad.append("%s:%d: cd %s" % (readme, n, m.group(1)))
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("page", [rel(p) for p in pages()])
def test_every_repository_path_a_page_cites_exists(page):
    """`doc/x.md`, `src/ASPH-TRIBO/y.cpp`, `../common/in.slide`: paths with a directory
    in backticks or links are files of the repository (outputs of the page's commands
    aside)."""
    path = os.path.join(SRC, page)
    files = repo_files()
    bad = []
    for n, w, code in named_files(path):
        if "/" not in w or w.startswith("/"):
            continue
        if not any(os.path.exists(os.path.normpath(os.path.join(b, w)))
                   for b in (os.path.dirname(path), SRC)) and not exists_in_repo(
                       w, os.path.dirname(path), files):
            bad.append("%s:%d: %s" % (page, n, w))
    assert not bad, "cited but not in the repository:\n" + "\n".join(bad)


def test_the_file_check_knows_outputs(tmp_path):
    page = tmp_path / "README.md"
    page.write_text("Run `in.here` and `missing.data`:\n\n"
                    "    mpirun -np 2 lmp_asph -in in.here -log log.x_$1\n"
                    "    asph-build -o new.data\n    asph-analyze friction log.lammps log.x_3\n"
                    "`new.groups`, `log.other`, `build/asphtribo-env.sh`\n")
    assert [w for _, w, _ in named_files(str(page))] == ["in.here", "missing.data", "in.here",
                                                         "log.other"]


# ------------------------------------------------------------ outside references

def test_nothing_refers_to_files_outside_the_repository():
    bad = []
    roots = [os.path.join(SRC, "README.md"), os.path.join(SRC, "doc"), os.path.join(SRC, "examples")]
    for root in roots:
        walk = [(os.path.dirname(root), [], [os.path.basename(root)])] if os.path.isfile(root) \
            else os.walk(root)
        for d, _, fs in walk:
            for f in fs:
                p = os.path.join(d, f)
                try:
                    with open(p, encoding="utf-8") as fh:
                        text = fh.read()
                except (UnicodeDecodeError, OSError):
                    continue                       # binary: images, restart files
                for n, line in enumerate(text.splitlines(), 1):
                    if any(w in line for w in OUTSIDE):
                        bad.append("%s:%d: %s" % (rel(p), n, line.strip()[:100]))
    assert not bad, "\n".join(bad)


# ------------------------------------------------------------------- cited tests

TESTNAME = re.compile(r"`(test_[A-Za-z0-9_]+)`")


def missing_tests(texts, unittest_dir):
    """the `test_NAME` spans of `texts` that are neither a test function (or class) in
    a file under unittest_dir nor a test file's name (unittest/GROUP/test_NAME.py)"""
    defined, files = set(), set()
    for path in glob.glob(os.path.join(unittest_dir, "**", "test_*.*"), recursive=True):
        files.add(os.path.splitext(os.path.basename(path))[0])
        with open(path, errors="replace") as f:
            defined.update(re.findall(r"^\s*(?:def|class)\s+(test_\w+)", f.read(), re.M))
    return sorted({n for t in texts for n in TESTNAME.findall(t)} - defined - files)


def test_every_test_a_page_cites_exists():
    texts = [open(p, errors="replace").read() for p in pages()]
    bad = missing_tests(texts, os.path.join(SRC, "unittest"))
    assert not bad, "pages cite tests that do not exist: %s" % bad


def test_the_test_name_check_finds_a_renamed_test(tmp_path):
    (tmp_path / "g").mkdir()
    (tmp_path / "g" / "test_a.py").write_text("def test_here():\n    pass\n")
    assert missing_tests(["`test_here`, `test_a`, `test_gone`"], str(tmp_path)) == ["test_gone"]


# ------------------------------------------------------------------- --help

TOOLS_MODULES = {"asph-build": "builder", "asph-analyze": "analysis", "asph-plot": "plots",
                 "asph-sweep": "sweep", "asph-figures": "figures"}


class _Parsed(Exception):
    pass


def tool_parser(module, monkeypatch):
    """The argparse parser that `module.main` builds (caught at parse_args)."""
    got = []

    def grab(self, *a, **kw):
        got.append(self)
        raise _Parsed()

    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", grab)
    with pytest.raises(_Parsed):
        module.main(["--help"])
    return got[0]


def walk_parsers(parser, name):
    yield name, parser
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for sub, p in a.choices.items():
                yield from walk_parsers(p, name + " " + sub)


def tools():
    return [t for t in TOOLS_MODULES if os.path.exists(os.path.join(TOOLS, t))]


def help_problems(parser, tool):
    """(number of options, [what lacks a help text or is missing from --help])."""
    bad, n = [], 0
    for name, p in walk_parsers(parser, tool):
        text = p.format_help()
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                helped = {c.dest for c in a._choices_actions if c.help}
                bad += ["%s %s: no help" % (name, s) for s in a.choices if s not in helped]
                continue
            n += 1
            label = "/".join(a.option_strings) or a.dest
            if not a.help or a.help == argparse.SUPPRESS or not a.help.strip():
                bad.append("%s %s: no help" % (name, label))
            for s in a.option_strings:
                if s not in text:
                    bad.append("%s %s: not in --help" % (name, s))
    return n, bad


@pytest.mark.parametrize("tool", tools())
def test_help_gives_every_option_a_help_text(tool, monkeypatch):
    mod = importlib.import_module("asphtribo_tools." + TOOLS_MODULES[tool])
    n, bad = help_problems(tool_parser(mod, monkeypatch), tool)
    assert n > 5 and not bad, "\n".join(bad)


def test_the_help_check_finds_an_option_without_help():
    ap = argparse.ArgumentParser(prog="t")
    ap.add_argument("--a", help="has one")
    sub = ap.add_subparsers(dest="cmd")
    s = sub.add_parser("s", help="a subcommand")
    s.add_argument("file", help="input")
    s.add_argument("-b", "--bare")
    sub.add_parser("quiet")
    n, bad = help_problems(ap, "t")
    assert n == 6 and bad == ["t quiet: no help", "t s -b/--bare: no help"], bad


@pytest.mark.parametrize("tool", tools())
def test_help_runs_for_the_tool_and_each_subcommand(tool, monkeypatch):
    mod = importlib.import_module("asphtribo_tools." + TOOLS_MODULES[tool])
    subs = [name.split()[1:] for name, _ in walk_parsers(tool_parser(mod, monkeypatch), tool)]
    for sub in subs:
        p = subprocess.run([sys.executable, os.path.join(TOOLS, tool), *sub, "--help"],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 0 and p.stdout.startswith("usage: " + " ".join([tool] + sub)), \
            p.stdout + p.stderr
