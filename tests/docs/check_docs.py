#!/usr/bin/env python3
"""Checks that the documentation points at things that exist.

  check_docs.py equations SOURCE_DIR   every `file:function` of docs/equations.md names a file
                                       that exists and a definition of that function, class or
                                       constant in it; every "model §N" / "ocp §N" a section
  check_docs.py links SOURCE_DIR       every Markdown link of README.md, CONTRIBUTING.md and
                                       docs/ points at a file that exists (and, with #anchor, at
                                       a heading of it); every docs file named in the docs, the
                                       sources, tests, scripts and scenarios exists; every reason
                                       the report gives names a bullet of docs/paper.md

Prints one line per broken reference and exits 1 if there is any.
"""
import re
import sys
import unicodedata
from pathlib import Path

SOURCE_EXT = {".cpp", ".hpp", ".h", ".py", ".toml", ".md", ".txt", ".sh", ".cmake", ".ipynb"}


# ---------------------------------------------------------------------------------------------
# Markdown headings and GitHub's anchors


def headings(text):
    """The headings of a Markdown text (outside fenced code blocks), in order."""
    out, fenced = [], False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        m = None if fenced else re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m:
            out.append(m.group(2))
    return out


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading).lower()
    kept = []
    for ch in text:
        cat = unicodedata.category(ch)
        if ch in " -" or cat[0] in "LMN" or cat == "Pc":
            kept.append(ch)
    return "".join(kept).replace(" ", "-")


def anchors(text):
    seen, out = {}, set()
    for h in headings(text):
        s = slug(h)
        n = seen.get(s, 0)
        out.add(s if n == 0 else f"{s}-{n}")
        seen[s] = n + 1
    return out


# ---------------------------------------------------------------------------------------------
# Definitions in C++ sources


def strip_comments(code):
    code = re.sub(r"/\*.*?\*/", " ", code, flags=re.S)
    return re.sub(r"//[^\n]*", "", code)


def _has_body(code, open_paren):
    """True if the parenthesis at `open_paren` closes a parameter list followed by a body."""
    depth, i = 0, open_paren
    while i < len(code):
        if code[i] == "(":
            depth += 1
        elif code[i] == ")":
            depth -= 1
            if depth == 0:
                break
        i += 1
    rest = code[i + 1 : i + 400]
    m = re.search(r"[{;=]", rest)
    # '{' a body; ':' before it a constructor's initialiser list; '=' default/delete or a value
    return bool(m) and m.group(0) in "{="


NOT_A_TYPE = {"return", "else", "if", "while", "for", "case", "throw", "new", "delete", "do"}


def defines(code, name):
    """Whether `code` (a C++ source) defines the function, type or constant `name` (the last
    component of a qualified name; the qualification is not enforced)."""
    last = name.split("::")[-1]
    e = re.escape(last)
    if re.search(rf"\b(class|struct|union|enum(\s+class)?)\s+{e}\b[^;]*\{{", code):
        return True
    if re.search(rf"\busing\s+{e}\s*=", code):
        return True
    if re.search(rf"\b(constexpr|const)\b[^;\n(]*\b{e}\s*(=|\{{)", code):
        return True
    for m in re.finditer(rf"(?m)^[ \t]*(?P<pre>[\w:<>,*& \t]*?)(?P<q>(\w+::)*){e}\s*\(", code):
        pre = m.group("pre").strip()
        q = m.group("q")
        words = pre.split()
        is_ctor = q.endswith(f"{last}::")
        if not pre and not is_ctor and not q:
            continue  # a call at the start of a statement
        if words and words[-1] in NOT_A_TYPE:
            continue
        if _has_body(code, m.end() - 1):
            return True
    return False


# ---------------------------------------------------------------------------------------------
# docs/equations.md


def expand_braces(path):
    m = re.search(r"\{([^}]*)\}", path)
    if not m:
        return [path]
    return [p for alt in m.group(1).split(",") for p in expand_braces(path[: m.start()] + alt + path[m.end() :])]


def cells(text):
    """The code references of equations.md: the 'code' column of every table row and the part
    after '→' of every bullet."""
    out = []
    for line in text.splitlines():
        if line.startswith("|") and not re.match(r"^\|[\s|:-]+\|$", line):
            cols = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cols) >= 3 and cols[2] != "code":
                out.append((line, cols[2], cols[3] if len(cols) > 3 else ""))
        elif line.startswith("- ") and "→" in line:
            out.append((line, line.split("→", 1)[1], ""))
    return out


PATHLIKE = re.compile(r"^[\w./{},-]+\.(cpp|hpp|h|py|toml)$")
IDENT = re.compile(r"^[A-Za-z_]\w*(::[A-Za-z_]\w*)*$")


def check_equations(root):
    doc = root / "docs" / "equations.md"
    text = doc.read_text(encoding="utf-8")
    errors = []
    sections = {
        "model": headings((root / "docs" / "model-formulation.md").read_text(encoding="utf-8")),
        "ocp": headings((root / "docs" / "ocp-formulation.md").read_text(encoding="utf-8")),
    }
    n_checked = 0
    for line, cell, formulation in cells(text):
        current = None
        depth = 0
        pos = 0
        for m in re.finditer(r"`([^`]*)`", cell):
            between = cell[pos : m.start()]
            depth += between.count("(") - between.count(")")
            pos = m.end()
            token = m.group(1)
            if ":" in token and PATHLIKE.match(token.split(":", 1)[0]):
                path, name = token.split(":", 1)
                files = expand_braces(path)
                for f in files:
                    if not (root / f).is_file():
                        errors.append(f"equations.md: `{token}`: {f} does not exist")
                        continue
                    n_checked += 1
                    if not defines(strip_comments((root / f).read_text(encoding="utf-8")), name):
                        errors.append(f"equations.md: `{token}`: no definition of {name} in {f}")
                current = files[-1] if len(files) == 1 else None
            elif PATHLIKE.match(token) or token.startswith(("src/", "include/", "apps/", "scenarios/", "data/")):
                for f in expand_braces(token.rstrip("*")):
                    if "*" in f:
                        if not list(root.glob(f)):
                            errors.append(f"equations.md: `{token}`: nothing matches")
                    elif not (root / f).exists():
                        errors.append(f"equations.md: `{token}`: {f} does not exist")
                    else:
                        n_checked += 1
                if PATHLIKE.match(token) and (root / token).is_file():
                    current = token
            elif depth == 0 and current and IDENT.match(token):
                n_checked += 1
                if not defines(strip_comments((root / current).read_text(encoding="utf-8")), token):
                    errors.append(f"equations.md: `{token}`: no definition in {current}")
        for kind, num in re.findall(r"\b(model|ocp) ((?:§\d+(?:\.\d+)*(?:,\s*)?)+)", formulation):
            for n in re.findall(r"§(\d+(?:\.\d+)*)", num):
                if not any(re.match(rf"^{re.escape(n)}\.?\s", h) for h in sections[kind]):
                    errors.append(f"equations.md: '{kind} §{n}': no such section in docs/{kind}-formulation.md")
    if n_checked < 40:
        errors.append(f"equations.md: only {n_checked} references found; the table format changed?")
    return errors, n_checked


# ---------------------------------------------------------------------------------------------
# Links


def doc_files(root):
    files = [root / "README.md", root / "CONTRIBUTING.md"]
    files += sorted((root / "docs").rglob("*.md"))
    return [f for f in files if f.is_file()]


def check_links(root):
    errors = []
    n = 0
    anchor_cache = {}

    def anchors_of(path):
        if path not in anchor_cache:
            anchor_cache[path] = anchors(path.read_text(encoding="utf-8"))
        return anchor_cache[path]

    for md in doc_files(root):
        text = md.read_text(encoding="utf-8")
        # fenced code is not prose
        prose = re.sub(r"(?ms)^\s*```.*?^\s*```", "", text)
        for m in re.finditer(r"\[[^\]]*\]\(([^)\s]+)\)", prose):
            target = m.group(1)
            if re.match(r"^[a-z]+:", target):
                continue  # http:, https:, mailto:
            n += 1
            file_part, _, anchor = target.partition("#")
            dest = (md.parent / file_part).resolve() if file_part else md
            rel = md.relative_to(root)
            if not dest.exists():
                errors.append(f"{rel}: link ({target}): {file_part} does not exist")
                continue
            if anchor and dest.suffix == ".md" and anchor not in anchors_of(dest):
                errors.append(f"{rel}: link ({target}): no heading with anchor #{anchor} in {dest.name}")
    # a docs file named anywhere in the repository's text files
    skip = {"build", ".git", "node_modules"}
    for f in root.rglob("*"):
        if not f.is_file() or f.suffix not in SOURCE_EXT:
            continue
        parts = f.relative_to(root).parts
        if parts[0] in skip or parts[0].startswith("build"):
            continue
        try:
            text = f.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        for m in re.finditer(r"(?<![\w/.])docs/((?:[\w-]+/)*[\w-]+\.md)", text):
            n += 1
            if not (root / "docs" / m.group(1)).is_file():
                errors.append(f"{f.relative_to(root)}: names docs/{m.group(1)}, which does not exist")
    return errors, n


# ---------------------------------------------------------------------------------------------
# The report's reasons (src/plot/report_page.cpp, table_verdicts): each names a bullet of
# docs/paper.md, "What the default reading leaves, and why"


def check_report_reasons(root):
    code = (root / "src" / "plot" / "report_page.cpp").read_text(encoding="utf-8")
    start = code.find("const auto reason = ")
    end = code.find("};", start)
    if start < 0 or end < 0:
        return ["src/plot/report_page.cpp: the reason lambda of table_verdicts was not found"], 0
    names = [n for n in re.findall(r'return "([^"]*)";', code[start:end]) if n]
    doc = (root / "docs" / "paper.md").read_text(encoding="utf-8")
    title = "## What the default reading leaves, and why"
    at = doc.find(title)
    if at < 0:
        return [f"docs/paper.md: no section '{title[3:]}' (the report's reasons point at it)"], len(names)
    following = doc.find("\n## ", at + len(title))
    section = doc[at : following if following >= 0 else len(doc)]
    bullets = set(re.findall(r"(?m)^- \*\*([^*]+)\*\*", section))
    errors = [
        f"src/plot/report_page.cpp: reason '{n}' is no bullet of docs/paper.md '{title[3:]}'"
        for n in names
        if n not in bullets
    ]
    if not names:
        errors.append("src/plot/report_page.cpp: no reason found in table_verdicts")
    return errors, len(names)


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("equations", "links"):
        print(__doc__, file=sys.stderr)
        return 2
    root = Path(sys.argv[2]).resolve()
    if sys.argv[1] == "equations":
        errors, n = check_equations(root)
    else:
        errors, n = check_links(root)
        reason_errors, n_reasons = check_report_reasons(root)
        errors, n = errors + reason_errors, n + n_reasons
    for e in errors:
        print(e)
    print(f"{sys.argv[1]}: {n} references checked, {len(errors)} broken")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
