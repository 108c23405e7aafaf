"""`phd lsp` driven by a real LSP client: PyPI's pytest-lsp (pygls and
lsprotocol), which starts the server over stdio as an editor does and
validates every message against the protocol's types.

Each test edits examples/tasks/corner.phd as a person would and checks
what the editor would show: diagnostics at the offending value, updated
after each change; hover with the evidence and the thesis equation; the
formatted text; code actions that, applied, leave a script that checks
clean. Expected numbers come from the thesis's closed forms (eq. 3.26,
3.29, 3.33) computed here, and reach diagnostics from `phd check --robot`
run on the same text.

Run by tests/lsp_pytest.rs (PHD_BIN names the binary under test).
"""

import json
import math
import os
import pathlib
import subprocess

import pytest
import pytest_lsp
from lsprotocol import types as t
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORNER_PATH = ROOT / "examples" / "tasks" / "corner.phd"
CORNER = CORNER_PATH.read_text()
URI = CORNER_PATH.as_uri()
PHD = os.environ.get("PHD_BIN", str(ROOT / "target" / "debug" / "phd"))


@pytest_lsp.fixture(config=ClientServerConfig(server_command=[PHD, "lsp"]))
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        t.InitializeParams(capabilities=client_capabilities("visual-studio-code"))
    )
    yield
    await lsp_client.shutdown_session()


# ---- text positions (LSP counts UTF-16 code units; corner.phd has "°"-free
# ASCII, but the edits below must not rely on that)


def position(text, offset):
    before = text[:offset]
    line = before.count("\n")
    start = before.rfind("\n") + 1
    return t.Position(line=line, character=len(before[start:].encode("utf-16-le")) // 2)


def offset(text, p):
    lines = text.split("\n")
    start = sum(len(l) + 1 for l in lines[: p.line])
    units = 0
    for i, c in enumerate(lines[p.line] if p.line < len(lines) else ""):
        if units >= p.character:
            return start + i
        units += len(c.encode("utf-16-le")) // 2
    return start + len(lines[p.line]) if p.line < len(lines) else len(text)


def span_of(text, needle, within=""):
    """The range of `needle`, searched after `within` (a unique context)."""
    base = text.index(within) if within else 0
    at = text.index(needle, base)
    return t.Range(start=position(text, at), end=position(text, at + len(needle)))


def apply(text, edits):
    for e in sorted(edits, key=lambda e: (e.range.start.line, e.range.start.character), reverse=True):
        a, b = offset(text, e.range.start), offset(text, e.range.end)
        text = text[:a] + e.new_text + text[b:]
    return text


# ---- the session


class Editor:
    def __init__(self, client):
        self.client = client
        self.version = 0
        self.text = None

    async def show(self, text):
        """Opens or changes the document; the diagnostics it is answered with."""
        self.version += 1
        if self.text is None:
            self.client.text_document_did_open(
                t.DidOpenTextDocumentParams(
                    text_document=t.TextDocumentItem(
                        uri=URI, language_id="phd", version=self.version, text=text
                    )
                )
            )
        else:
            self.client.text_document_did_change(
                t.DidChangeTextDocumentParams(
                    text_document=t.VersionedTextDocumentIdentifier(uri=URI, version=self.version),
                    content_changes=[t.TextDocumentContentChangeWholeDocument(text=text)],
                )
            )
        self.text = text
        await self.client.wait_for_notification(t.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        return list(self.client.diagnostics[URI])

    async def actions(self, diagnostic):
        result = await self.client.text_document_code_action_async(
            t.CodeActionParams(
                text_document=t.TextDocumentIdentifier(uri=URI),
                range=diagnostic.range,
                context=t.CodeActionContext(diagnostics=[diagnostic]),
            )
        )
        return result or []


def codes(diagnostics):
    """The error codes (the RV-M1 that corner.phd names adds an E0402
    warning, as `phd check --robot` does)."""
    return [d.code for d in errors(diagnostics)]


def errors(diagnostics):
    return [d for d in diagnostics if d.severity == t.DiagnosticSeverity.Error]


async def test_the_example_opens_without_errors(client):
    d = await Editor(client).show(CORNER)
    assert errors(d) == [], [(x.code, x.message) for x in d]


async def test_diagnostics_sit_on_the_value_and_follow_each_edit(client):
    ed = Editor(client)
    over = CORNER.replace("force 8.9 N along normal", "force 30 N along normal", 1)
    d = await ed.show(over)
    assert codes(d) == ["E0309"]
    d = errors(d)
    assert d[0].range == span_of(over, "30 N", "force 30 N")

    fast = CORNER.replace("speed 20 mm/s", "speed 300 mm/s", 1)
    d = await ed.show(fast)
    assert codes(d) == ["E0310"]
    assert errors(d)[0].range == span_of(fast, "300 mm/s")

    d = await ed.show(CORNER)
    assert errors(d) == []

    # A typo is one diagnostic with a suggestion, not a cascade.
    typo = CORNER.replace("guarded to_stop", "guardd to_stop", 1)
    d = await ed.show(typo)
    d = errors(d)
    assert len(d) == 1 and "did you mean `guarded`" in d[0].message, d
    assert d[0].range.start.line == span_of(typo, "guardd").start.line


def phd_check(text, *args):
    out = subprocess.run(
        [PHD, "check", *args, "--format", "json", "-"],
        input=text,
        capture_output=True,
        text=True,
    )
    return [json.loads(l) for l in out.stdout.splitlines() if l.strip().startswith("{")]


async def test_reach_is_checked_against_the_robot_the_script_names(client):
    ed = Editor(client)
    far = CORNER.replace("[250, -60, 200]", "[900, -60, 200]", 1)
    d = await ed.show(far)
    assert "E0401" in codes(d), d
    unreachable = next(x for x in d if x.code == "E0401")
    assert unreachable.range == span_of(far, "[900, -60, 200]")
    # What `phd check` says with the same model (line numbers 1-based).
    cli = phd_check(far, "--robot", str(ROOT / "targets" / "robots" / "rv_m1.urdf"))
    assert sorted((c["code"], c["line"]) for c in cli) == sorted(
        (x.code, x.range.start.line + 1) for x in d
    )
    # Without a robot model phd check cannot say it, and neither can the
    # server for a robot it cannot find.
    assert "E0401" not in [c["code"] for c in phd_check(far)]
    unknown = far.replace("robot rv_m1", "robot no_such_arm", 1)
    assert "E0401" not in codes(await ed.show(unknown))


def eq_3_33(f_max, theta_b_deg, phi_deg, d):
    s = math.sin(math.radians(theta_b_deg))
    return f_max * s / (math.radians(phi_deg) * d * (1 + s))


async def test_hover_shows_the_evidence_and_the_equation(client):
    ed = Editor(client)
    await ed.show(CORNER)
    at = span_of(CORNER, "stiffness across <= 0.64").start
    hover = await client.text_document_hover_async(
        t.HoverParams(text_document=t.TextDocumentIdentifier(uri=URI), position=at)
    )
    md = hover.contents.value
    assert "along_corner" in md and "misalignment 6 deg" in md, md
    k = eq_3_33(12, 20, 6, 45)
    assert f"≤ {k:.3f} N/mm (eq. 3.33)" in md, (k, md)


async def test_formatting_gives_the_canonical_text(client):
    ed = Editor(client)
    messy = CORNER.replace("  robot rv_m1", "      robot    rv_m1", 1).replace(
        "speed 40 mm/s", "speed   40   mm/s", 1
    )
    await ed.show(messy)
    edits = await client.text_document_formatting_async(
        t.DocumentFormattingParams(
            text_document=t.TextDocumentIdentifier(uri=URI),
            options=t.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )
    assert apply(messy, edits) == CORNER


async def only_fix(ed, diagnostic):
    actions = await ed.actions(diagnostic)
    assert len(actions) == 1, actions
    action = actions[0]
    assert action.kind == t.CodeActionKind.QuickFix
    return action, apply(ed.text, action.edit.changes[URI])


async def test_a_direction_is_normalised(client):
    ed = Editor(client)
    d = await ed.show(CORNER.replace("[0, 1, 0] > 6.2 N", "[0, 2, 0] > 6.2 N", 1))
    assert codes(d) == ["E0301"]
    _, fixed = await only_fix(ed, errors(d)[0])
    assert fixed == CORNER
    assert errors(await ed.show(fixed)) == []


def last_digit(k):
    """One unit in the fourth significant digit of `k`."""
    return 10 ** (math.floor(math.log10(k)) - 3)


async def test_an_edge_stiffness_is_re_derived_from_its_evidence(client):
    ed = Editor(client)
    stiff = CORNER.replace("stiffness across <= 0.64 N/mm", "stiffness across <= 2 N/mm", 1)
    d = await ed.show(stiff)
    assert codes(d) == ["E0306"]
    d = errors(d)
    assert d[0].range == span_of(stiff, "across <= 2 N/mm")
    action, fixed = await only_fix(ed, d[0])
    k = eq_3_33(12, 20, 6, 45)  # along_corner's evidence
    written = float(fixed.split("stiffness across <= ", 1)[1].split(" N/mm", 1)[0])
    # eq. 3.33's bound rounded down to four significant digits.
    assert 0 <= k - written < last_digit(k), (written, k)
    assert errors(await ed.show(fixed)) == []


async def test_a_surface_stiffness_is_re_derived_to_the_thesis_bounds(client):
    ed = Editor(client)
    line = "stiffness x >= 0.8 N/mm, y <= 1.2 N/mm, z >= 0.8 N/mm"
    soft = CORNER.replace(line, "stiffness x >= 0.3 N/mm, y <= 3 N/mm, z >= 0.8 N/mm", 1)
    d = await ed.show(soft)
    assert codes(d) == ["E0306", "E0306"]  # x too soft, y too stiff
    action, fixed = await only_fix(ed, errors(d)[0])
    # across_floor: φ 1.5°, b 10 mm, d 189 mm, f_max 12 N, μ 0.66 (§3.6:
    # eq. 3.37 gives 0.823, eq. 3.38 1.213).
    k_xz = 12 * (math.radians(1.5) + 0.66) / 10
    k_y = 12 / (2 * math.radians(1.5) * 189)
    assert round(k_xz, 3) == 0.823 and round(k_y, 3) == 1.213
    statement = fixed.split("comply in surface(normal [0, 0, -1]) {\n", 1)[1].splitlines()[0]
    values = [float(w) for w in statement.replace(",", " ").split() if w[0].isdigit()]
    assert len(values) == 3, statement
    x, y, z = values
    # Lower bounds rounded up, the upper one down, to four digits.
    assert x == z and 0 <= x - k_xz < last_digit(k_xz), (x, k_xz)
    assert 0 <= k_y - y < last_digit(k_y), (y, k_y)
    assert errors(await ed.show(fixed)) == []


@pytest.mark.parametrize(
    "threshold, code", [("0.5 N", "E0307"), ("0.6 N", "E0307"), ("3.5 N", "E0313")]
)
async def test_a_threshold_is_moved_into_the_demonstrated_range(client, threshold, code):
    ed = Editor(client)
    needle = "[0, -0.6, -0.8] > 2.4 N"
    edited = CORNER.replace(needle, needle.replace("2.4 N", threshold), 1)
    d = await ed.show(edited)
    assert codes(d) == [code]
    d = errors(d)
    assert d[0].range == span_of(edited, threshold, "[0, -0.6, -0.8] >")
    action, fixed = await only_fix(ed, d[0])
    # approach: steady_max 0.6 N, transition_min 2.4 N (thesis §5.2).
    assert fixed == CORNER
    assert errors(await ed.show(fixed)) == []


async def test_no_action_where_no_fix_is_known(client):
    ed = Editor(client)
    d = await ed.show(CORNER.replace("force 8.9 N along normal", "force 30 N along normal", 1))
    assert codes(d) == ["E0309"]
    assert await ed.actions(errors(d)[0]) == []
