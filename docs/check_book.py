#!/usr/bin/env python3
"""Checks the book (docs/src/, in SUMMARY.md's order) against the repository it describes.

- Every ```sh block runs, in order, from the repository root, each in its own `bash -e -o pipefail`
  (its own process group: whatever it leaves running is ended when it is done); it fails the check
  when it exits non-zero or outlasts its `timeout=S` (default 120 s). A ```sh,no-run block must start
  with a comment line `# not run: <reason>`. Other shell languages (bash, console, shell) are refused:
  every command is either run or says why not.
- A ```text block right after a run ```sh (or ```python) block (nothing but blank lines between) is the output the
  book quotes: each of its non-blank lines must appear in what the block printed (stdout and stderr),
  in that order; `...` or `…` inside a line stands for any text, a line of only `...` / `…` for any
  lines. ```text,output says the same explicitly (and is an error anywhere else).
- ```python blocks run with this interpreter from the repository root, unless ```python,no-run
  (first line `# not run: <reason>`).
- ```toml,scenario and ```toml,campaign blocks are checked by `fmu-master check` (the master's own
  parsers and validation, the FMUs' model descriptions loaded): an inline block as a file in `dir=D`
  (default scenarios/ and scenarios/campaigns/), a block that is an `{{#include FILE...}}` as FILE
  itself. ```toml,no-check needs a first line `# not checked: <reason>`; a ```toml block says which.
- ```rust blocks must be `{{#include}}`s of a workspace crate's examples/ (which `cargo test` builds),
  or compile and run as they are (`mdbook test docs`, which the stage runs).
- Links: every relative link of the book, README.md and CHANGELOG.md resolves (files, and `#anchors`
  to headings); a book chapter links only inside the book (the rendered book has no repository files)
  and names repository files as code spans instead, and every such span (`master/src/lib.rs`,
  `ros2/src/frames.rs::a_test`) must name a file or folder that exists.
- Every chapter file in docs/src is listed in SUMMARY.md, and every listed file exists.

Usage: docs/check_book.py [--no-run] [--only CHAPTER.md ...] [--fmu-master PATH]
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "docs" / "src"
DEFAULT_TIMEOUT = 120.0
SHELLS = {"bash", "shell", "console", "zsh", "shell-session"}
# Top-level entries whose paths are generated, never in git: a code span naming them is not checked.
GENERATED = {"target", "results", "docs/book", "docs/src/figures", "fuzz/artifacts", "fuzz/seeds"}


@dataclass
class Block:
    file: Path
    line: int  # 1-based line of the opening fence
    lang: str
    attrs: dict[str, str]
    flags: set[str]
    text: str  # with includes resolved
    include: Path | None = None  # the file of a block that is one {{#include}}
    after_run_sh: bool = False  # directly follows a ```sh block that runs


@dataclass
class Report:
    errors: list[str] = field(default_factory=list)
    ran: int = 0
    checked_toml: int = 0
    outputs: int = 0
    links: int = 0
    paths: int = 0

    def error(self, where: str, message: str) -> None:
        self.errors.append(f"{where}: {message}")
        print(f"error: {where}: {message}", flush=True)


def rel(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


# ---------------------------------------------------------------------------------------------------
# SUMMARY.md and the chapters


def chapters(report: Report) -> list[Path]:
    summary = BOOK / "SUMMARY.md"
    listed: list[Path] = []
    for n, line in enumerate(summary.read_text().splitlines(), 1):
        for target in re.findall(r"\]\(([^)]+)\)", line):
            path = (BOOK / target).resolve()
            if not path.is_file():
                report.error(f"{rel(summary)}:{n}", f"lists {target}, which does not exist")
            elif path not in listed:
                listed.append(path)
    for md in sorted(BOOK.rglob("*.md")):
        if md.name != "SUMMARY.md" and md.resolve() not in listed:
            report.error(rel(md), "is not listed in SUMMARY.md (add one line there)")
    return listed


INCLUDE = re.compile(r"\{\{#include\s+([^}\s]+)\s*\}\}")


def resolve_includes(text: str, base: Path, where: str, report: Report) -> tuple[str, Path | None]:
    """mdBook's {{#include FILE}}, {{#include FILE:ANCHOR}}, {{#include FILE:A:B}} (lines A..B)."""
    only: Path | None = None

    def one(m: re.Match[str]) -> str:
        nonlocal only
        spec = m.group(1)
        name, _, rest = spec.partition(":")
        path = (base / name).resolve()
        if not path.is_file():
            report.error(where, f"{{{{#include {spec}}}}}: {name} does not exist")
            return ""
        only = path
        lines = path.read_text().splitlines()
        if not rest:
            return "\n".join(lines)
        if re.fullmatch(r"\d*:?\d*", rest):
            a, _, b = rest.partition(":")
            start = int(a) - 1 if a else 0
            end = int(b) if b else len(lines)
            return "\n".join(lines[start:end])
        inside, out, found = False, [], False
        for line in lines:
            if re.search(rf"ANCHOR_END:\s*{re.escape(rest)}\b", line):
                inside = False
            elif re.search(rf"ANCHOR:\s*{re.escape(rest)}\b", line):
                inside, found = True, True
            elif inside and "ANCHOR" not in line:
                out.append(line)
        if not found:
            report.error(where, f"{{{{#include {spec}}}}}: no `ANCHOR: {rest}` in {name}")
        return "\n".join(out)

    stripped = text.strip()
    whole = INCLUDE.fullmatch(stripped) is not None
    resolved = INCLUDE.sub(one, text)
    return resolved, (only if whole else None)


FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})(.*)$")


def blocks_and_prose(path: Path, report: Report) -> tuple[list[Block], list[tuple[int, str]]]:
    """The fenced blocks of a chapter, and its prose lines (outside blocks) with their numbers."""
    lines = path.read_text().splitlines()
    blocks: list[Block] = []
    prose: list[tuple[int, str]] = []
    i = 0
    previous_sh_runs = False  # the last block was a run sh and only blank lines followed it
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            if lines[i].strip():
                previous_sh_runs = False
            prose.append((i + 1, lines[i]))
            i += 1
            continue
        indent, fence, info = m.groups()
        start = i
        body = []
        i += 1
        while i < len(lines) and not re.match(rf"^\s*{re.escape(fence[0])}{{{len(fence)},}}\s*$", lines[i]):
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        if i == len(lines):
            report.error(f"{rel(path)}:{start + 1}", "code block never closed")
        i += 1
        parts = [p.strip() for p in info.strip().split(",") if p.strip()]
        lang = parts[0] if parts else ""
        attrs, flags = {}, set()
        for p in parts[1:]:
            if "=" in p:
                k, _, v = p.partition("=")
                attrs[k.strip()] = v.strip()
            else:
                flags.add(p)
        where = f"{rel(path)}:{start + 1}"
        text, include = resolve_includes("\n".join(body), path.parent, where, report)
        block = Block(path, start + 1, lang, attrs, flags, text, include, after_run_sh=previous_sh_runs)
        blocks.append(block)
        previous_sh_runs = lang in ("sh", "python") and "no-run" not in flags
    return blocks, prose


# ---------------------------------------------------------------------------------------------------
# Running blocks and comparing output


def output_matches(expected: str, actual: str) -> str | None:
    """None when every expected line appears in `actual`, in order; else the first line that does not."""
    norm = lambda s: re.sub(r"\s+", " ", s.strip())  # noqa: E731
    have = [norm(line) for line in actual.splitlines()]
    pos = 0
    for line in expected.splitlines():
        want = norm(line)
        if not want or want in ("...", "…"):
            continue
        parts = re.split(r"\.\.\.|…", want)
        pattern = re.compile(".*".join(re.escape(p) for p in parts))
        while pos < len(have) and not pattern.fullmatch(have[pos]):
            pos += 1
        if pos == len(have):
            return line
        pos += 1
    return None


def run_script(argv: list[str], script: str, timeout: float, env: dict[str, str]) -> tuple[int | None, str, float]:
    """Runs `script` on `argv`'s standard input in its own process group, from the repository root;
    returns (exit code or None on timeout, the merged output, seconds)."""
    started = time.monotonic()
    with tempfile.TemporaryFile() as out:
        proc = subprocess.Popen(argv, cwd=ROOT, env=env, stdin=subprocess.PIPE, stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True)
        assert proc.stdin is not None
        proc.stdin.write(script.encode())
        proc.stdin.close()
        try:
            code: int | None = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            code = None
        # Whatever the block started and left running (a server it put in the background) ends now.
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            time.sleep(0.2)
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()
        out.seek(0)
        text = out.read().decode(errors="replace")
    return code, text, time.monotonic() - started


def not_run_reason(block: Block, word: str) -> bool:
    first = block.text.lstrip("\n").split("\n", 1)[0].strip()
    return re.fullmatch(rf"#\s*not {word}:\s*\S.*", first) is not None


def check_blocks(blocks: list[Block], args: argparse.Namespace, env: dict[str, str], report: Report) -> None:
    last_output: str | None = None
    last_where = ""
    for block in blocks:
        where = f"{rel(block.file)}:{block.line}"
        if block.lang == "":
            report.error(where, "a block without a language is Rust to `mdbook test`: name it (```text, ...)")
            continue
        if block.lang in SHELLS:
            report.error(where, f"```{block.lang}: shell blocks are ```sh (run) or ```sh,no-run")
            continue
        if block.lang == "sh":
            if "no-run" in block.flags:
                if not not_run_reason(block, "run"):
                    report.error(where, "a ```sh,no-run block starts with `# not run: <reason>`")
                last_output = None
                continue
            if args.no_run:
                last_output = None
                continue
            timeout = float(block.attrs.get("timeout", DEFAULT_TIMEOUT))
            print(f"---- {where}", flush=True)
            for line in block.text.strip().splitlines():
                print(f"  $ {line}")
            code, output, seconds = run_script(["bash", "-e", "-o", "pipefail"], block.text, timeout, env)
            report.ran += 1
            print(f"  ({seconds:.1f} s)", flush=True)
            if code is None:
                report.error(where, f"did not finish in {timeout:.0f} s; its output:\n{output[-4000:]}")
            elif code != 0:
                report.error(where, f"exit status {code}; its output:\n{output[-4000:]}")
            last_output, last_where = output, where
            continue
        if block.lang == "text" and (block.after_run_sh or "output" in block.flags):
            if not block.after_run_sh:
                report.error(where, "```text,output must follow the ```sh (or ```python) block whose output it is")
            elif last_output is not None:
                missing = output_matches(block.text, last_output)
                report.outputs += 1
                if missing is not None:
                    report.error(where, f"the output of {last_where} no longer has the line the book quotes:\n"
                                 f"  {missing.strip()}\nit printed:\n{last_output[-4000:]}")
            last_output = None
            continue
        if block.lang != "python":
            last_output = None
        if block.lang == "python":
            if "no-run" in block.flags:
                if not not_run_reason(block, "run"):
                    report.error(where, "a ```python,no-run block starts with `# not run: <reason>`")
                continue
            if args.no_run:
                continue
            print(f"---- {where} (python)", flush=True)
            # As a script file (not stdin): Dask and multiprocessing re-import the main module by its path.
            with tempfile.NamedTemporaryFile("w", suffix=".py", prefix="book-") as script:
                script.write(block.text + "\n")
                script.flush()
                code, output, seconds = run_script([sys.executable, script.name], "",
                                                   float(block.attrs.get("timeout", DEFAULT_TIMEOUT)), env)
            report.ran += 1
            print(f"  ({seconds:.1f} s)", flush=True)
            if code != 0:
                report.error(where, f"the Python block failed ({'timeout' if code is None else code}):\n"
                             f"{output[-4000:]}")
            last_output, last_where = output, where
            continue
        if block.lang == "toml":
            check_toml(block, where, args, env, report)
            continue
        if block.lang == "rust":
            if block.include is not None:
                if block.include.parent.name != "examples" or not (block.include.parent.parent / "Cargo.toml").is_file():
                    report.error(where, "a Rust {{#include}} shows a crate's examples/ file (cargo test builds it)")
                elif "ignore" not in block.flags:
                    report.error(where, "an included example is ```rust,ignore (cargo builds it, not mdbook test)")
            elif "ignore" in block.flags or "no_run" in block.flags:
                report.error(where, "a Rust snippet either compiles (mdbook test) or is an included example")
            continue


def check_toml(block: Block, where: str, args: argparse.Namespace, env: dict[str, str], report: Report) -> None:
    kinds = {"scenario", "campaign"} & block.flags
    if "no-check" in block.flags:
        if not not_run_reason(block, "checked"):
            report.error(where, "a ```toml,no-check block starts with `# not checked: <reason>`")
        return
    if len(kinds) != 1:
        report.error(where, "a ```toml block is toml,scenario, toml,campaign or toml,no-check")
        return
    kind = kinds.pop()
    if block.include is not None:
        target, temporary = block.include, False
    else:
        directory = ROOT / block.attrs.get("dir", "scenarios" if kind == "scenario" else "scenarios/campaigns")
        if not directory.is_dir():
            report.error(where, f"dir={rel(directory)} is not a folder")
            return
        target = directory / f".book-{block.file.stem}-{block.line}.toml"
        target.write_text(block.text + "\n")
        temporary = True
    try:
        result = subprocess.run([args.fmu_master, "check", str(target)], cwd=ROOT, env=env,
                                capture_output=True, text=True, timeout=60)
        report.checked_toml += 1
        if result.returncode != 0:
            report.error(where, f"`fmu-master check` refuses this {kind}:\n{result.stderr.strip()}")
        elif f"{kind} " not in result.stdout:
            report.error(where, f"`fmu-master check` read it as something else than a {kind}: {result.stdout.strip()}")
    finally:
        if temporary:
            target.unlink()


# ---------------------------------------------------------------------------------------------------
# Links and paths


def heading_ids(path: Path) -> set[str]:
    """The ids mdBook gives the headings of a Markdown file (and GitHub, for the README)."""
    ids: set[str] = set()
    counts: dict[str, int] = {}
    in_code = False
    for line in path.read_text().splitlines():
        if FENCE.match(line):
            in_code = not in_code
            continue
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if in_code or not m:
            continue
        text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", m.group(1))
        text = re.sub(r"[`*_]", lambda c: "_" if c.group(0) == "_" else "", text)
        slug = "".join(ch for ch in text.lower().strip().replace(" ", "-") if ch.isalnum() or ch in "-_")
        n = counts.get(slug, 0)
        counts[slug] = n + 1
        ids.add(slug if n == 0 else f"{slug}-{n}")
    return ids


LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
CODE_SPAN = re.compile(r"(?<!`)`([^`\n]+)`(?!`)")
PATHLIKE = re.compile(r"[A-Za-z0-9_.\-]+(?:/[A-Za-z0-9_.\-]+)+/?(?:::[A-Za-z0-9_:]+)?")


def top_level_entries() -> set[str]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout
    return {line.split("/", 1)[0] for line in out.splitlines() if "/" in line}


def check_links(path: Path, prose: list[tuple[int, str]], in_book: bool, tops: set[str], report: Report) -> None:
    for n, line in prose:
        where = f"{rel(path)}:{n}"
        for target in LINK.findall(line):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                continue
            report.links += 1
            name, _, anchor = target.partition("#")
            dest = (path.parent / name).resolve() if name else path.resolve()
            if in_book and name.startswith("figures/"):
                # docs/build.sh copies the paper's figures from results/paper/ (written by `fmu-master paper`).
                dest = ROOT / "results" / "paper" / name[len("figures/"):]
                if not dest.exists():
                    report.error(where, f"figure {name}: {rel(dest)} does not exist (run `fmu-master paper`)")
                continue
            if not dest.exists():
                report.error(where, f"link to {target}: {rel(dest)} does not exist")
                continue
            if in_book and name and not str(dest).startswith(str(BOOK.resolve())):
                report.error(where, f"link to {target} leaves the book: name a repository file as `{rel(dest)}`")
                continue
            if anchor and dest.suffix == ".md" and anchor not in heading_ids(dest):
                report.error(where, f"link to {target}: {rel(dest)} has no heading #{anchor}")
        for span in CODE_SPAN.findall(re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", line)):
            span = span.strip()
            if not PATHLIKE.fullmatch(span):
                continue
            file_part = span.split("::", 1)[0].rstrip("/")
            first = file_part.split("/", 1)[0]
            if first not in tops or any(file_part == g or file_part.startswith(g + "/") for g in GENERATED):
                continue
            report.paths += 1
            if not (ROOT / file_part).exists():
                report.error(where, f"`{span}` names {file_part}, which is not in the repository")
            elif "::" in span and (ROOT / file_part).is_file():
                item = span.rsplit("::", 1)[1]
                if not re.search(rf"\b{re.escape(item)}\b", (ROOT / file_part).read_text(errors="replace")):
                    report.error(where, f"`{span}`: {file_part} has no `{item}`")


# ---------------------------------------------------------------------------------------------------


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--no-run", action="store_true", help="check everything but run no block")
    parser.add_argument("--only", nargs="*", default=None, help="chapters (file names) to run blocks of")
    parser.add_argument("--fmu-master", default=str(ROOT / "target" / "release" / "fmu-master"))
    args = parser.parse_args()
    args.fmu_master = str(Path(args.fmu_master).resolve())

    report = Report()
    started = time.monotonic()
    env = dict(os.environ)
    env["PATH"] = f"{Path(args.fmu_master).parent}{os.pathsep}{env.get('PATH', '')}"
    tops = top_level_entries()
    files = chapters(report)
    for chapter in files:
        blocks, prose = blocks_and_prose(chapter, report)
        if args.only is None or chapter.name in args.only:
            check_blocks(blocks, args, env, report)
        check_links(chapter, prose, True, tops, report)
    for page in (ROOT / "README.md", ROOT / "CHANGELOG.md"):
        if page.is_file():
            _, prose = blocks_and_prose(page, report)
            check_links(page, prose, False, tops, report)
    print(f"book: {len(files)} chapters; ran {report.ran} blocks, compared {report.outputs} outputs, "
          f"checked {report.checked_toml} TOML files, {report.links} links, {report.paths} repository paths "
          f"in {time.monotonic() - started:.0f} s")
    if report.errors:
        print(f"book: {len(report.errors)} error(s)")
        return 1
    print("book: no errors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
