"""Assemble the documentation site's sources (run by ./scripts/docs).

Writes a MkDocs docs folder (default target/docs-src) from the repository:

- the repository's Markdown pages (README.md, docs/*.md, python/README.md,
  examples/README.md, benches/compare/RESULTS.md, ARCHITECTURE.md,
  CHANGELOG.md) copied at their own relative paths, so that the links
  between them work unchanged in the site as on the repository; a
  repository file they link to that is not a page (a source file) is
  copied beside them, so that the link resolves in the site too;
- the pages of docs/site/ (the site's own: about, Python API);
- reference/keys.md, every configuration key, rendered from the JSON
  Schema that `cargo run -p aeroplate --example config_schema` prints;
- reference/cli.md, the `--help` of the CLI and of every subcommand,
  found from the help itself (nested ones too);
- gallery/, every figure of `aeroplate reproduce` with its report, and the
  plot of each example script.

Nothing here is committed: the folder is a build product.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Optional

ROOT = Path(__file__).resolve().parents[2]

#: The repository's own pages, at their paths in the repository.
PAGES = [
    "README.md",
    "ARCHITECTURE.md",
    "CHANGELOG.md",
    "python/README.md",
    "examples/README.md",
    "benches/compare/RESULTS.md",
]

#: The order of the top-level tables in the keys reference (that of a case
#: file, `aeroplate preset show default`); a table the schema has and this
#: list lacks comes after them, so a new table is never left out.
TABLE_ORDER = [
    "plate",
    "matrix",
    "gpl",
    "patch",
    "control",
    "flow",
    "load",
    "modes",
    "analysis",
    "discretization",
    "materials",
    "layer",
]


def log(msg: str) -> None:
    print(f"docs: {msg}", file=sys.stderr, flush=True)


# --------------------------------------------------------------------------
# The repository's pages
# --------------------------------------------------------------------------

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")


def copy_pages(out: Path) -> list[str]:
    """Copy the repository's pages and what they link to; return the pages."""
    pages = list(PAGES) + sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))
    for rel in pages:
        dst = out / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(ROOT / rel, dst)
    # Repository files (not pages) the pages link to: copied, so the link
    # works in the site (MkDocs checks every relative link).
    for rel in pages:
        text = (ROOT / rel).read_text(encoding="utf-8")
        for m in LINK.finditer(text):
            target = (m.group(1) or m.group(2)).split("#", 1)[0]
            if not target or re.match(r"^[a-z]+:", target) or target.endswith(".md"):
                continue
            src = (ROOT / rel).parent / target
            if src.is_file():
                dst = out / src.resolve().relative_to(ROOT)
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(src, dst)
    # The site's own pages (docs/site/), at their paths too.
    for page in sorted((ROOT / "docs" / "site").glob("*.md")):
        dst = out / page.relative_to(ROOT)
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(page, dst)
    return pages


# --------------------------------------------------------------------------
# The keys reference, from the schema
# --------------------------------------------------------------------------

DOC_PAGES = {p.stem: p.name for p in (ROOT / "docs").glob("*.md")}


def prose(text: Optional[str], here: str = "reference") -> str:
    """A doc comment as one Markdown paragraph: rustdoc links as code,
    mentions of the docs' pages as links (from a page in `here`)."""
    if not text:
        return ""
    # [`crate::a::B::c`] -> `B::c`; [`X`] -> `X` (rustdoc intra-doc links).
    text = re.sub(r"\[`(?:crate::)?(?:[a-z_]+::)*([^`]+)`\](?!\()", r"`\1`", text)

    def link(m: re.Match[str]) -> str:
        name = m.group(2)
        return f"[{m.group(0)}](../docs/{DOC_PAGES[name]})" if name in DOC_PAGES else m.group(0)

    # Outside code spans only.
    parts = re.split(r"(`[^`]*`)", text)
    for i in range(0, len(parts), 2):
        parts[i] = re.sub(r"\b(docs/)?([A-Za-z-]+)\.md\b", link, parts[i])
    text = "".join(parts)
    paragraphs = [" ".join(p.split()) for p in re.split(r"\n\s*\n", text)]
    return "<br>".join(p for p in paragraphs if p)


def cell(text: str) -> str:
    """Text safe inside a Markdown table cell: a `|` outside code spans as
    an entity (inside them the table extension leaves it alone)."""
    parts = re.split(r"(`[^`]*`)", text)
    return "".join(p if i % 2 else p.replace("|", "&#124;") for i, p in enumerate(parts))


class Schema:
    def __init__(self, schema: dict[str, Any]):
        self.root = schema
        self.defs = schema.get("$defs", {})

    def resolve(self, node: dict[str, Any]) -> dict[str, Any]:
        while "$ref" in node:
            node = self.defs[node["$ref"].rsplit("/", 1)[1]]
        return node

    def branches(self, node: dict[str, Any]) -> list[dict[str, Any]]:
        """The non-null alternatives of a node (an Option, an untagged enum)."""
        node = self.resolve(node)
        alts = node.get("anyOf") or (node.get("oneOf") if not self.choices(node) else None)
        if not alts:
            return [node]
        out = []
        for a in alts:
            if a.get("type") == "null":
                continue
            out.extend(self.branches(a))
        return out

    def choices(self, node: dict[str, Any]) -> list[tuple[Any, str]]:
        """The named choices of an enum of strings: (value, description)."""
        node = self.resolve(node)
        alts = node.get("oneOf", [])
        if alts and all("const" in a for a in alts):
            return [(a["const"], a.get("description", "")) for a in alts]
        if "enum" in node:
            return [(v, "") for v in node["enum"]]
        return []

    def is_table(self, node: dict[str, Any]) -> bool:
        return any(
            "properties" in b or isinstance(b.get("additionalProperties"), dict) or self.is_table_array(b)
            for b in self.branches(node)
        )

    def is_table_array(self, node: dict[str, Any]) -> bool:
        items = node.get("items")
        return isinstance(items, dict) and "properties" in self.resolve(items)

    def type_name(self, node: dict[str, Any]) -> str:
        """A key's type in words."""
        names = []
        for b in self.branches(node):
            ch = self.choices(b)
            if ch:
                names.append("one of " + ", ".join(f"`{json.dumps(v)}`" for v, _ in ch))
                continue
            if "const" in b:
                names.append(f"`{json.dumps(b['const'])}`")
                continue
            t = b.get("type")
            if isinstance(t, list):
                t = next((x for x in t if x != "null"), None)
            if t == "array":
                items = b.get("items", {})
                inner = self.type_name(items) if isinstance(items, dict) else "value"
                n = b.get("minItems")
                if n is not None and n == b.get("maxItems"):
                    names.append(f"array of {n} {plural(inner)}")
                else:
                    names.append(f"array of {plural(inner)}")
            elif t == "integer":
                names.append("integer >= 0" if b.get("format", "").startswith("uint") else "integer")
            elif t:
                names.append(str(t))
        return " or ".join(dict.fromkeys(names)) or "value"


def plural(t: str) -> str:
    if t.startswith("array of"):
        return t.replace("array of", "arrays of", 1)
    return {"number": "numbers", "integer": "integers", "string": "strings", "boolean": "booleans"}.get(t, t)


def fmt_default(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, str):
        return f'`"{v}"`'
    if isinstance(v, bool):
        return f"`{str(v).lower()}`"
    if isinstance(v, float) and (abs(v) >= 1e5 or (v != 0 and abs(v) < 1e-3)):
        return "`" + re.sub(r"e([+-])0*(\d)", lambda m: "e" + m.group(1).lstrip("+") + m.group(2), f"{v:.6g}") + "`"
    return f"`{json.dumps(v)}`"


def render_keys(schema_json: dict[str, Any]) -> tuple[str, int]:
    """The keys reference page and the number of keys in it."""
    s = Schema(schema_json["schema"])
    props = s.root["properties"]
    order = [t for t in TABLE_ORDER if t in props] + sorted(t for t in props if t not in TABLE_ORDER)
    out = [
        "# Every configuration key",
        "",
        "Every key a case file (TOML) takes, table by table: its type, its default and what it means. "
        "The same dotted keys are the CLI's `--set KEY=VALUE` and the Python package's "
        '`Model.with_(**{"KEY": value})` / `Model.from_dict`. A file is read as written: '
        "a table it omits takes the defaults below (the built-in case's, `aeroplate preset show default`), "
        "except the optional tables (`[patch]`, `[control]`, `[load]`, `[materials.NAME]`, `[[layer]]`), "
        "which are absent unless given. A default is that of a key omitted *inside* a table that is given; "
        "a key without one is required there or, where its description says so, absent.",
        "",
        "!!! note",
        "    This page is generated from the serde types of the case file "
        "(`aeroplate::input::schema::config_schema`, derived with `schemars`; the descriptions are the "
        "fields' doc comments in `crates/core/src/input/config.rs`), so it cannot drift from what "
        "`aeroplate` reads. `tests/config_schema.rs` fails when a key or a choice has no description.",
        "",
    ]
    count = 0
    for name in order:
        count += render_table(s, name, props[name], out)
    return "\n".join(out) + "\n", count


def render_table(s: Schema, path: str, node: dict[str, Any], out: list[str]) -> int:
    """One table's section (and its nested tables'); returns its key count."""
    count = 0
    branches = s.branches(node)
    heading_forms = []
    tables: list[dict[str, Any]] = []
    entry_of_map = None
    for b in branches:
        if "properties" in b:
            # A nested key's table (modes.target) is written inline.
            inline = "." in path and not path.endswith(".NAME")
            heading_forms.append(f"{path} = {{ ... }}" if inline else f"[{path}]")
            tables.append(b)
        elif s.is_table_array(b):
            heading_forms.append(f"[[{path}]]")
            tables.append(s.resolve(b["items"]))
        elif isinstance(b.get("additionalProperties"), dict):
            entry_of_map = b["additionalProperties"]
    if entry_of_map is not None:
        return render_map(s, path, node, out)
    # A table given as [patch] or as [[patch]] entries has the same keys.
    table = tables[0]
    title = " or ".join(f"`{h}`" for h in dict.fromkeys(heading_forms))
    out.append(f"## {title} {{#{path.replace('.', '-')}}}")
    out.append("")
    own = prose(node.get("description"))
    typ = prose(s.resolve(node).get("description")) if "$ref" in node else ""
    described = table.get("description")
    # The field's own words ("`[plate]`.") only when they add to the table's.
    if own and (own == typ or prose(described).startswith(own.rstrip("."))):
        own = ""
    for text in dict.fromkeys(t for t in [prose(described), own, typ] if t):
        out.append(text)
        out.append("")
    if len(branches) > 1 and any("description" in b for b in s.resolve(node).get("anyOf", [])):
        for b in s.resolve(node)["anyOf"]:
            if b.get("description"):
                out.append(f"- {prose(b['description'])}")
        out.append("")
    required = set(table.get("required", []))
    rows = []
    nested = []
    choice_notes = []
    for key in sorted(table["properties"]):
        prop = table["properties"][key]
        if s.is_table(prop):
            nested.append((f"{path}.{key}", prop))
            rows.append(
                (
                    key,
                    "table",
                    "",
                    prose(prop.get("description")) + f" See [`{path}.{key}`](#{path.replace('.', '-')}-{key}).",
                )
            )
            count += 1
            continue
        count += 1
        default = fmt_default(prop.get("default"))
        if not default and key in required:
            default = "required"
        rows.append((key, s.type_name(prop), default, prose(prop.get("description"))))
        # A named choice: what each value means.
        for b in s.branches(prop):
            ch = s.choices(b)
            if ch and any(d for _, d in ch):
                choice_notes.append((key, ch))
        # A key that is a point or a string (a sensor): its alternatives.
        alts = [a for a in s.branches(prop) if a.get("description")]
        if len(alts) > 1:
            choice_notes.append((key, [(s.type_name(a), a["description"]) for a in alts]))
    out.append("| key | type | default | description |")
    out.append("|---|---|---|---|")
    for key, typ_, default, desc in rows:
        out.append(f"| `{key}` | {cell(typ_)} | {cell(default)} | {cell(desc)} |")
    out.append("")
    for key, ch in choice_notes:
        out.append(f"`{path}.{key}`:")
        out.append("")
        for v, d in ch:
            shown = f"`{json.dumps(v)}`" if not (isinstance(v, str) and (" " in v or "`" in v)) else v
            out.append(f"- {shown}: {prose(d)}")
        out.append("")
    for npath, nprop in nested:
        count += render_table(s, npath, nprop, out)
    return count


def render_map(s: Schema, path: str, node: dict[str, Any], out: list[str]) -> int:
    """A table of named entries ([materials.NAME]): one section for an entry."""
    entry = next(b["additionalProperties"] for b in s.branches(node) if isinstance(b.get("additionalProperties"), dict))
    anchor = path.replace(".", "-")
    if not any("properties" in b for b in s.branches(s.resolve(entry))):
        # Named values, not tables ([design] free = { "control.kd" = [0, 3e5] }).
        out.append(f"## `{path} = {{ NAME = ... }}` {{#{anchor}}}")
        out.append("")
        described = prose(s.resolve(entry).get("description"))
        out.append(
            prose(node.get("description")) + f" Each entry is `NAME = {s.type_name(entry)}` (NAME: a key): {described}"
        )
        out.append("")
        return 1
    out.append(f"## `[{path}]` {{#{anchor}}}")
    out.append("")
    out.append(prose(node.get("description")) + f" Each entry is a `[{path}.NAME]` table (NAME: any name).")
    out.append("")
    return 1 + render_table(s, f"{path}.NAME", entry, out)


# --------------------------------------------------------------------------
# The CLI reference, from --help
# --------------------------------------------------------------------------


def help_text(cli: str, args: list[str]) -> str:
    env = dict(os.environ, NO_COLOR="1", COLUMNS="100")
    p = subprocess.run([cli, *args, "--help"], capture_output=True, text=True, env=env, check=True)
    return p.stdout


def subcommands(text: str) -> list[str]:
    """The subcommands a clap help lists under `Commands:` (but `help`)."""
    names = []
    inside = False
    for line in text.splitlines():
        if line.strip() == "Commands:":
            inside = True
            continue
        if inside:
            if not line.strip() or not line.startswith(" "):
                break
            m = re.match(r"^  ([a-z][\w-]*)(\s{2,}|$)", line)
            if m and m.group(1) != "help":
                names.append(m.group(1))
    return names


def render_cli(cli: str) -> tuple[str, int]:
    out = [
        "# The command line",
        "",
        "The help of `aeroplate` and of every subcommand, as the built binary prints it "
        "(`aeroplate --help`, `aeroplate SUBCOMMAND --help`). This page is generated at build time "
        "from the binary, so a new command or flag appears here by itself.",
        "",
    ]
    count = 0

    def visit(args: list[str], depth: int) -> None:
        nonlocal count
        text = help_text(cli, args)
        name = " ".join(["aeroplate", *args])
        count += 1
        out.append(f"{'#' * min(depth + 2, 4)} `{name}`")
        out.append("")
        out.append("```text")
        out.append(text.rstrip())
        out.append("```")
        out.append("")
        for sub in subcommands(text):
            visit([*args, sub], depth + 1)

    visit([], 0)
    return "\n".join(out) + "\n", count


# --------------------------------------------------------------------------
# The gallery
# --------------------------------------------------------------------------


def run_reproduce(cli: str, dst: Path, quick: bool) -> float:
    dst.mkdir(parents=True, exist_ok=True)
    args = [cli, "reproduce", "--output-dir", str(dst)] + (["--quick"] if quick else [])
    log("running " + " ".join(["aeroplate", *args[1:]]))
    t0 = time.monotonic()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    return time.monotonic() - t0


def link_files(report: str) -> str:
    """`fig3.csv` mentions in the report as links to the files beside it."""
    return re.sub(r"`((?:table|fig)\d+\.(?:csv|svg))`", r"[`\1`](\1)", report)


EXAMPLES = [
    # script, arguments, what the plot shows
    ("table1_frequencies", [], "Table 1: omega_bar of Song et al.'s plate, epoxy / X / O"),
    ("fig3_frequency_vs_gpl", [], "Fig. 3: relative change of omega_1 vs the GPL weight fraction"),
    ("fig4_critical_mach_vs_gpl", [], "Fig. 4: Ma_c vs the GPL weight fraction, X vs O"),
    ("fig5_eigenvalue_sweeps", [], "Fig. 5 (and 8, 11, 14 with --preset): tracked Re/Im(lambda) vs Mach"),
    ("fig6_time_responses", [], "Fig. 10 (and the other time responses with --preset): w and the control voltage"),
]


def run_examples(python: str, dst: Path) -> list[tuple[str, str, str, float]]:
    """Run each example script; return (script, image, caption, seconds)."""
    dst.mkdir(parents=True, exist_ok=True)
    done = []
    names = sorted(p.stem for p in (ROOT / "examples").glob("*.py") if not p.stem.startswith("_"))
    known = {e[0] for e in EXAMPLES} | {"monte_carlo_dask"}
    unknown = [n for n in names if n not in known]
    plan = [e for e in EXAMPLES if e[0] in names] + [(n, [], f"`{n}.py`") for n in unknown]
    for name, extra, caption in plan:
        img = dst / f"{name}.png"
        log(f"running examples/{name}.py")
        t0 = time.monotonic()
        subprocess.run(
            [python, str(ROOT / "examples" / f"{name}.py"), *extra, "--output", str(img)],
            check=True,
            stdout=subprocess.DEVNULL,
            cwd=ROOT / "examples",
        )
        done.append((name, img.name, caption, time.monotonic() - t0))
    if "monte_carlo_dask" in names:
        img = dst / "monte_carlo_dask.png"
        log("running examples/monte_carlo_dask.py (a small run)")
        t0 = time.monotonic()
        args = ["--samples", "24", "--workers", "2", "--modes", "8", "4", "16", "--seed", "1"]
        subprocess.run(
            [python, str(ROOT / "examples" / "monte_carlo_dask.py"), *args, "--plot", str(img)],
            check=True,
            stdout=subprocess.DEVNULL,
            cwd=ROOT / "examples",
        )
        caption = (
            "Not in the paper: the distribution of Ma_c under random GPL properties on a Dask cluster "
            f"(a small run for the gallery: `{' '.join(args)}`; the script's defaults draw 100 samples "
            "on the built-in basis)"
        )
        done.append(("monte_carlo_dask", img.name, caption, time.monotonic() - t0))
    return done


def render_gallery(
    report: str, figures: Path, quick: bool, seconds: float, examples: list[tuple[str, str, str, float]]
) -> str:
    plan = (
        "`aeroplate reproduce --quick`: **the quick plan (small bases, a coarse Mach step), not converged**; "
        "the full plan is `aeroplate reproduce --output-dir DIR` without `--quick`"
        if quick
        else "`aeroplate reproduce --output-dir DIR` (the full plan, as a user runs it)"
    )
    out = [
        "# Gallery",
        "",
        "Every figure below is made when the site is built, by the commands it names: nothing here is "
        "drawn by hand or kept from an earlier run.",
        "",
        "## The paper's figures: `aeroplate reproduce`",
        "",
        f"Made by {plan}; that run took {seconds:.0f} s on the machine that built this site. "
        "Each figure's numbers, beside the paper's, are in [the report](reproduce/report.md); "
        "each CSV holds the plotted data.",
        "",
    ]
    seen: set[str] = set()
    for section in re.split(r"^## ", report, flags=re.M)[1:]:
        title = section.splitlines()[0].strip()
        files = list(dict.fromkeys(re.findall(r"((?:table|fig)\d+)\.svg", section)))
        # "fig6.svg ... fig15.svg": every figure of the range that exists.
        if "..." in section and files:
            lo, hi = files[0], files[-1]
            num = lambda n: int(re.sub(r"\D", "", n))  # noqa: E731
            files = sorted(
                (p.stem for p in figures.glob("fig*.svg") if num(lo) <= num(p.stem) <= num(hi)),
                key=num,
            )
            files = [f for f in files if f not in seen]
        if not files:
            continue
        out.append(f"### {title}")
        out.append("")
        for f in files:
            seen.add(f)
            out.append(f"![{f}](reproduce/{f}.svg)")
            out.append("")
            out.append(f"`{f}.svg` ([data](reproduce/{f}.csv))")
            out.append("")
    rest = sorted((p.stem for p in figures.glob("*.svg") if p.stem not in seen), key=str)
    if rest:
        out.append("### Other figures")
        out.append("")
        for f in rest:
            out.append(f"![{f}](reproduce/{f}.svg)")
            out.append("")
    out += [
        "## The examples' plots",
        "",
        "Each script of [examples/](../examples/README.md), run as "
        "`python examples/NAME.py --output NAME.png` (matplotlib, the installed package).",
        "",
    ]
    for name, img, caption, sec in examples:
        out.append(f"### `{name}.py`")
        out.append("")
        out.append(f"{caption} ({sec:.1f} s).")
        out.append("")
        out.append(f"![{name}](examples/{img})")
        out.append("")
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cli", required=True, help="the built aeroplate binary")
    ap.add_argument("--schema", required=True, help="the JSON of the config_schema example")
    ap.add_argument("--out", default=str(ROOT / "target" / "docs-src"))
    ap.add_argument("--quick", action="store_true", help="the quick plan of aeroplate reproduce")
    ap.add_argument("--python", default=sys.executable, help="the Python that runs the examples")
    args = ap.parse_args()

    out = Path(args.out).resolve()
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    copy_pages(out)

    (out / "reference").mkdir()
    keys, n_keys = render_keys(json.loads(Path(args.schema).read_text(encoding="utf-8")))
    (out / "reference" / "keys.md").write_text(keys, encoding="utf-8")
    cli, n_cmds = render_cli(args.cli)
    (out / "reference" / "cli.md").write_text(cli, encoding="utf-8")
    log(f"keys reference: {n_keys} keys; CLI reference: {n_cmds} commands")

    gallery = out / "gallery"
    figures = gallery / "reproduce"
    seconds = run_reproduce(args.cli, figures, args.quick)
    report = (figures / "report.md").read_text(encoding="utf-8")
    (figures / "report.md").write_text(link_files(report), encoding="utf-8")
    examples = run_examples(args.python, gallery / "examples")
    (gallery / "index.md").write_text(render_gallery(report, figures, args.quick, seconds, examples), encoding="utf-8")
    log(f"gallery: reproduce {seconds:.0f} s, {len(examples)} example plots")


if __name__ == "__main__":
    main()
