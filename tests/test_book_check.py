"""The book's checker (docs/check_book.py) on pages written for the test: each rule it promises fails the
check when broken and passes when kept, so a command the book shows cannot stop working unnoticed."""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("check_book", REPO / "docs" / "check_book.py")
check_book = importlib.util.module_from_spec(spec)
sys.modules["check_book"] = check_book
spec.loader.exec_module(check_book)

FENCE = "```"


def page(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "chapter.md"
    path.write_text(text.replace("'''", FENCE))
    return path


def run_page(path: Path, no_run: bool = False) -> list[str]:
    report = check_book.Report()
    blocks, prose = check_book.blocks_and_prose(path, report)
    args = argparse.Namespace(no_run=no_run, fmu_master="/nonexistent/fmu-master")
    check_book.check_blocks(blocks, args, dict(check_book.os.environ), report)
    return report.errors


@pytest.mark.parametrize("expected, actual, ok", [
    ("a\nb", "a\nx\nb\n", True),                  # in order, other lines between
    ("b\na", "a\nb\n", False),                    # order matters
    ("x = ... ms", "x = 12.5 ms", True),          # ... stands for any text inside a line
    ("x = … ms", "x = 3 ms", True),
    ("x = ... ms", "x = 3 s", False),
    ("a\n...\nc", "a\nb\nc", True),
    ("a   b", "a b", True),                       # runs of blanks are one
    ("a.b", "aXb", False),                        # everything else is literal
])
def test_quoted_output_matches_in_order_with_elisions(expected, actual, ok):
    assert (check_book.output_matches(expected, actual) is None) == ok


def test_a_run_block_passes_and_its_quoted_output_is_compared(tmp_path):
    good = page(tmp_path, "'''sh\necho one; echo two\n'''\n\n'''text\none\ntwo\n'''\n")
    assert run_page(good) == []
    drifted = page(tmp_path, "'''sh\necho one; echo three\n'''\n\n'''text\none\ntwo\n'''\n")
    errors = run_page(drifted)
    assert len(errors) == 1 and "no longer has the line the book quotes" in errors[0] and "two" in errors[0]


def test_a_failing_command_fails_the_check_with_its_output(tmp_path):
    errors = run_page(page(tmp_path, "'''sh\necho about to fail\nfalse\necho never\n'''\n"))
    assert len(errors) == 1 and "exit status 1" in errors[0] and "about to fail" in errors[0]
    # set -o pipefail: a failure inside a pipe counts too.
    assert len(run_page(page(tmp_path, "'''sh\nfalse | cat\n'''\n"))) == 1


def test_a_block_that_outlasts_its_timeout_fails_and_what_it_started_is_ended(tmp_path):
    errors = run_page(page(tmp_path, "'''sh,timeout=1\nsleep 30 &\nsleep 30\n'''\n"))
    assert len(errors) == 1 and "did not finish in 1 s" in errors[0]


def test_text_after_prose_or_after_a_no_run_block_is_not_output(tmp_path):
    text = ("'''sh\necho hi\n'''\n\nProse.\n\n'''text\nnot printed\n'''\n\n"
            "'''sh,no-run\n# not run: needs hardware\nflash-the-board\n'''\n\n'''text\nwhatever\n'''\n")
    assert run_page(page(tmp_path, text)) == []


def test_every_shell_block_is_run_or_says_why_not(tmp_path):
    assert len(run_page(page(tmp_path, "'''sh,no-run\nflash-the-board\n'''\n"))) == 1
    assert len(run_page(page(tmp_path, "'''sh,no-run\n# not run:\nflash-the-board\n'''\n"))) == 1
    assert run_page(page(tmp_path, "'''sh,no-run\n# not run: needs a board\nflash-the-board\n'''\n")) == []
    for lang in ("bash", "console", "shell"):
        errors = run_page(page(tmp_path, f"'''{lang}\necho hi\n'''\n"))
        assert len(errors) == 1 and "```sh" in errors[0], lang


def test_python_blocks_run_and_their_output_is_compared(tmp_path):
    assert run_page(page(tmp_path, "'''python\nprint(6 * 7)\n'''\n\n'''text\n42\n'''\n")) == []
    assert len(run_page(page(tmp_path, "'''python\nraise SystemExit(3)\n'''\n"))) == 1
    assert len(run_page(page(tmp_path, "'''python,no-run\nimport OMSimulator\n'''\n"))) == 1


def test_a_toml_block_says_what_it_is(tmp_path):
    errors = run_page(page(tmp_path, "'''toml\na = 1\n'''\n"), no_run=True)
    assert len(errors) == 1 and "toml,scenario" in errors[0]
    assert run_page(page(tmp_path, "'''toml,no-check\n# not checked: a fragment\na = 1\n'''\n"), no_run=True) == []


def test_includes_resolve_like_mdbook_and_a_missing_one_is_an_error(tmp_path):
    (tmp_path / "s.toml").write_text("x = 1\n# ANCHOR: part\ny = 2\n# ANCHOR_END: part\nz = 3\n")
    report = check_book.Report()
    text, whole = check_book.resolve_includes("{{#include s.toml:part}}", tmp_path, "here", report)
    assert (text, whole, report.errors) == ("y = 2", (tmp_path / "s.toml").resolve(), [])
    text, _ = check_book.resolve_includes("{{#include s.toml:2:3}}", tmp_path, "here", report)
    assert text == "# ANCHOR: part\ny = 2"
    check_book.resolve_includes("{{#include gone.toml}}", tmp_path, "here", report)
    check_book.resolve_includes("{{#include s.toml:nope}}", tmp_path, "here", report)
    assert len(report.errors) == 2


def test_links_anchors_and_repository_paths_must_resolve(tmp_path):
    (tmp_path / "other.md").write_text("# A heading, with `code`\n")
    path = tmp_path / "page.md"
    path.write_text("# Top\n[ok](other.md#a-heading-with-code) [self](#top) [web](https://example.org)\n"
                    "[gone](missing.md) [bad anchor](other.md#nope)\n"
                    "`master/src/lib.rs` `master/src/no_such_file.rs` `target/fmu/AuvPlant.fmu` `a/b`\n"
                    "`dcp/tests/state_machine.rs::the_book_step_example_is_what_the_slave_does`\n"
                    "`dcp/tests/state_machine.rs::no_such_test`\n")
    report = check_book.Report()
    _, prose = check_book.blocks_and_prose(path, report)
    check_book.check_links(path, prose, False, check_book.top_level_entries(), report)
    joined = "\n".join(report.errors)
    assert len(report.errors) == 4, joined
    assert "missing.md" in joined and "#nope" in joined
    assert "no_such_file.rs" in joined and "no `no_such_test`" in joined


def test_the_book_itself_passes_the_checks_that_need_no_run():
    """Every chapter listed, every block marked, every link and named path resolving (the stage runs the
    blocks too)."""
    report = check_book.Report()
    tops = check_book.top_level_entries()
    for chapter in check_book.chapters(report):
        blocks, prose = check_book.blocks_and_prose(chapter, report)
        for block in blocks:
            where = f"{chapter.name}:{block.line}"
            if block.lang in check_book.SHELLS:
                report.error(where, "not sh")
            if block.lang in ("sh", "python") and "no-run" in block.flags \
                    and not check_book.not_run_reason(block, "run"):
                report.error(where, "no reason")
        check_book.check_links(chapter, [(n, l) for n, l in prose if "figures/" not in l], True, tops, report)
    assert report.errors == []
