"""docs/python.md: its example runs as shown, and it documents every public name."""

import pathlib

import hush
from conftest import SOURCE

DOC = SOURCE / "docs" / "python.md"


def code_block_named(markdown, name):
    """The code block after the line "`NAME`:" (as tests/docs/api_doc_test.cpp reads api.md)."""
    label = f"\n`{name}`:\n```"
    at = markdown.find(label)
    if at < 0:
        return None
    begin = markdown.find("\n", at + len(label))
    end = markdown.find("\n```\n", begin)
    return None if begin < 0 or end < 0 else markdown[begin + 1:end + 1]


def test_the_example_runs_verbatim(tmp_path, monkeypatch):
    code = code_block_named(DOC.read_text(), "example.py")
    assert code, "docs/python.md has no block after a line `example.py`:"
    monkeypatch.chdir(SOURCE)  # the example names worlds/... as from the repository root
    namespace = {"__name__": "__main__"}
    exec(compile(code, str(DOC) + ":example.py", "exec"), namespace)


def test_every_public_name_is_documented():
    text = DOC.read_text()
    for name in hush.__all__:
        assert f"`{name}" in text or f"hush.{name}" in text, f"docs/python.md does not name {name}"


def test_every_function_has_a_docstring():
    for name in hush.__all__:
        obj = getattr(hush, name)
        assert obj.__doc__ and obj.__doc__.strip(), f"hush.{name} has no docstring"


def test_code_block_named_finds_the_block_after_its_label_only():
    markdown = "text\n`a.py`:\n```python\none\ntwo\n```\n\n`b.py` is not a label\n"
    assert code_block_named(markdown, "a.py") == "one\ntwo\n"
    assert code_block_named(markdown, "b.py") is None
    assert pathlib.Path(DOC).exists()
