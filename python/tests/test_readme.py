"""The README's Python example runs as written, and every line of the output shown after it
(its ```text output block) is what it prints, in order (a line ending in ``...`` matches by
its start)."""

import contextlib
import io
import os

from conftest import ROOT


def blocks(text):
    out, info, lines = [], None, []
    for line in text.splitlines():
        fence = line.strip().startswith("```")
        if fence and info is None:
            info, lines = line.strip()[3:].strip(), []
        elif fence:
            out.append((info, lines))
            info = None
        elif info is not None:
            lines.append(line)
    return out


def test_readme_python_example_runs_and_prints_what_it_shows(tmp_path):
    found = blocks((ROOT / "README.md").read_text())
    # The package's example: the ```python block followed by its ```text output (the FMU
    # section's FMPy snippet has no output block of its own).
    python = [k for k, (info, _) in enumerate(found[:-1])
              if info == "python" and found[k + 1][0] == "text output"]
    assert len(python) == 1, "one ```python block with a ```text output block expected in README.md"
    k = python[0]
    code = "\n".join(found[k][1])
    printed = io.StringIO()
    here = os.getcwd()
    os.chdir(tmp_path)
    (tmp_path / "model-spec").symlink_to(ROOT / "model-spec")
    try:
        with contextlib.redirect_stdout(printed):
            exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    finally:
        os.chdir(here)
    assert (tmp_path / "double_pendulum_bode.png").stat().st_size > 0, "no Bode plot written"
    output = [l.strip() for l in printed.getvalue().splitlines()]
    at = 0
    for want in found[k + 1][1]:
        want = want.strip()
        prefix = want[:-3] if want.endswith("...") else None
        hits = [i for i in range(at, len(output))
                if (output[i].startswith(prefix) if prefix is not None else output[i] == want)]
        assert hits, f"README: `{want}` is not printed (after line {at}):\n" + "\n".join(output)
        at = hits[0] + 1
