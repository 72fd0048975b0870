#!/usr/bin/python3
"""Fuzzes `runout check` with mutated site folders.

From the repository's good sites (sites/*, tests/data/good/*, tests/data/sites/*) and the material
files they reference, writes COUNT mutated site folders into a temporary folder (each gets its own
copy of its materials in SITE/materials/, which runout searches first) and runs

    RUNOUT check SITE [--set KEY=VALUE ...]

on each. Mutations: deleted keys and tables, swapped types (string, array, table, boolean, date
for a number, and the reverse), extreme numbers (1e308, -0, nan, inf, huge integers, 1e-320, ...),
truncation at a random byte, binary garbage, duplicated tables and keys, unicode and invalid UTF-8,
very long strings, keys and lines, deeply nested arrays, deleted or redirected material files, and
mutated --set overrides. Every case comes from a seed derived from --seed and its number, so a run
is reproducible and a single case can be regenerated alone (--only).

A case fails when runout ends by a signal, times out, exits with a status other than 0 (valid)
or 2 (bad input), exits 2 with nothing on stderr, exits 0 with nothing on stdout, or prints a
sanitizer report ("ERROR: AddressSanitizer", "runtime error:"). Failing cases are copied, with
the command, its outputs and the mutations applied, into the folder printed at the end (--keep).
Exit status: 0 when no case failed, 1 otherwise, 2 for bad arguments.

Standard library only (Debian's /usr/bin/python3).
"""

import argparse
import concurrent.futures
import os
import random
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

SANITIZER_MARKERS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:",
                     "SUMMARY: UndefinedBehaviorSanitizer", "AddressSanitizer:DEADLYSIGNAL")

KEY_LINE = re.compile(r"^(\s*)([A-Za-z0-9_.\-\"']+)(\s*=\s*)(.*)$")
TABLE_LINE = re.compile(r"^\s*\[([^\]]*)\]")

EXTREME_NUMBERS = [
    "1e308", "-1e308", "1.7976931348623157e308", "1e309", "-0", "-0.0", "+0.0", "0", "0.0",
    "nan", "+nan", "-nan", "inf", "+inf", "-inf", "1e-320", "4.9e-324", "-1e-320", "2.2250738585072014e-308",
    "9223372036854775807", "-9223372036854775808", "9223372036854775808", "99999999999999999999999",
    "2147483647", "2147483648", "-2147483649", "4294967296", "1e15", "1e16", "-1", "1", "1e6",
    "1e-5", "0x7fffffffffffffff", "0o777", "0b1010", "1_000_000", "1e+1000", "-1e-1000",
    "0.000000000000000000000000000000000000001", "123456789012345678901234567890.5",
]

# Numbers inside the allowed ranges but at their far ends: they reach the scene and the grid.
EDGE_VALUES = {
    "step.height_m": ["1000", "1e-320", "1e-9", "999.999"],
    "step.aspect_ratio": ["100", "1e-320", "1e-9", "0.001"],
    "step.width_m": ["1000", "1e-320", "1e-9"],
    "step.domain_length_m": ["100000", "1e-320", "0", "99999.9"],
    "grid.cell_size_m": ["1e-320", "1e-9", "1e-5", "100", "0.0001"],
    "grid.points_per_cell": ["6", "1"],
    "base.layer_cells": ["4", "1"],
    "base.layer_thickness_m": ["0.0001", "0.02", "-1"],
    "base.model": ['"weak_layer"'],
    "base.friction_angle_deg": ["89", "0", "1e-320"],
    "base.layer_cohesion_kPa": ["1e6", "0", "1e-320"],
    "solver.end_time_s": ["1e7", "1e-320"],
    "solver.cfl": ["1", "1e-320"],
    "solver.gravity_m_s2": ["100", "1e-320"],
    "solver.stiffness_scale": ["1e-6", "1"],
    "solver.debug_time_step_s": ["1e3", "1e-320"],
    "solver.threads": ["256", "0"],
    "walls.gate_removal_time_s": ["1e6", "2"],
    "walls.back_friction_angle_deg": ["89", "1e-320"],
    "initial.relaxation_max_steps": ["100000000", "0"],
    "output.frame_interval_s": ["1e6", "1e-320"],
    "output.sample_interval_s": ["1e6", "1e-320"],
    "material.density_kg_m3": ["30000", "1e-320"],
    "material.unit_weight_kN_m3": ["300", "1e-320"],
    "material.youngs_modulus_MPa": ["1e6", "1e-320"],
    "material.poisson_ratio": ["0.4999999999", "0", "1e-320"],
    "material.cohesion_kPa": ["1e6", "0", "1e-320"],
    "material.friction_angle_deg": ["89", "0", "1e-320"],
    "material.dilatancy_angle_deg": ["89", "14", "1e-320"],
    "material.tension_cutoff_kPa": ["1e6", "1e-320"],
    "material.k0": ["3", "1e-320"],
    "material.softening.plastic_strain": ["10", "1e-320"],
}

OTHER_TYPES = [
    '"abc"', '""', '"0.6"', '"0,6"', '"30%"', '"0.6 m"', "[1, 2]", "[]", "[[1], [2]]", '["a", 1.0]',
    "{ a = 1 }", "{}", "true", "false", "1979-05-27T07:32:00Z", "1979-05-27", "07:32:00", "3", "3.5",
    "'literal'", '"""multi\nline"""', "abc", "0,6", "30%", ".%", "..5%", '"5e-400%"', "0.6 m", "= 1", "", "[1, 2",
    '"unterminated',
]

UNICODE_TEXTS = [
    "\"\u00e9\u00e8\u00ea \u4e2d\u6587 \U0001F5FB\"", "\"\\u0000\"", "\"a\\u0000b\"", "\"\u202eevil\"",
    "\"\u200b\u200b\"", "\"\ufeff\"", "\"\\uD800\"", "\"\\U0010FFFF\"", "\"\\U00110000\"", "\"\u0301\"",
    "1\u00a0.0", "\uff11\uff12", "\"\\x41\"", "\"\\q\"",
]

INVALID_UTF8 = [b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80", b"\xc0\xaf", b"\x00",
                b"\xef\xbb\xbf"]

MATERIAL_REFERENCES = [
    '""', '"/"', '"."', '".."', '"../../../../../../etc/passwd"', '"materials"', '"site.toml"',
    '"materials/"', '"no_such_material"', '".toml"', '"a.toml"', '"materials/../site.toml"',
    '"/dev/null"', '"/dev/zero.toml"', '"/proc/self/mem"', '"granular_phi30\\u0000x"',
    '"' + "m" * 5000 + '"', '"' + "a/" * 3000 + 'b.toml"', '"' + "\u00e9" * 300 + '"',
]


class SiteText:
    """A TOML file as lines, with the table each line belongs to: enough to find keys and values."""

    def __init__(self, text):
        self.lines = text.split("\n")

    def text(self):
        return "\n".join(self.lines)

    def key_lines(self):
        """(line index, dotted key, table) of every `key = value` line."""
        found = []
        table = ""
        for index, line in enumerate(self.lines):
            header = TABLE_LINE.match(line)
            if header and not KEY_LINE.match(line):
                table = header.group(1).strip().strip("[]").strip()
                continue
            match = KEY_LINE.match(line)
            if match and not line.lstrip().startswith("#"):
                key = match.group(2)
                found.append((index, f"{table}.{key}" if table else key, table))
        return found

    def table_spans(self):
        """(first line, end line) of every [table] with its keys."""
        starts = [i for i, line in enumerate(self.lines) if TABLE_LINE.match(line) and not KEY_LINE.match(line)]
        return [(start, starts[k + 1] if k + 1 < len(starts) else len(self.lines)) for k, start in enumerate(starts)]

    def set_value(self, index, value):
        match = KEY_LINE.match(self.lines[index])
        self.lines[index] = match.group(1) + match.group(2) + match.group(3) + value


def schema_keys():
    """Every dotted key of docs/sites.md's reference tables (site keys, then material keys)."""
    keys = []
    table = None
    reference = REPO / "docs" / "sites.md"
    if not reference.is_file():
        return sorted(EDGE_VALUES)
    for line in reference.read_text(encoding="utf-8").splitlines():
        header = re.match(r"^### \[([\w.]+)\]", line)
        if header:
            table = header.group(1)
            continue
        row = re.match(r"^\| `([\w.]+)` \|", line)
        if row and table and not row.group(1).endswith(".toml"):
            keys.append(f"{table}.{row.group(1)}")
    return keys or sorted(EDGE_VALUES)


def good_sites():
    sites = []
    for parent in (REPO / "sites", REPO / "tests" / "data" / "good", REPO / "tests" / "data" / "sites"):
        if parent.is_dir():
            sites += sorted(path for path in parent.iterdir() if (path / "site.toml").is_file())
    return sites


def material_reference(site_text):
    match = re.search(r'^\s*material\s*=\s*"([^"]*)"', site_text, re.MULTILINE)
    return match.group(1) if match else "granular_phi30"


def find_material(site, reference):
    """The file runout would read for step.material: the site's materials/, then the repository's."""
    if "/" in reference or reference.endswith(".toml"):
        path = site / reference
        return path if path.is_file() else None
    for folder in (site / "materials", REPO / "materials"):
        path = folder / f"{reference}.toml"
        if path.is_file():
            return path
    return None


# ---- mutations: each takes (rng, case) and returns a one-line description ----

class Case:
    def __init__(self, folder, site_text, materials):
        self.folder = folder
        self.site = SiteText(site_text)
        self.materials = {name: SiteText(text) for name, text in materials.items()}  # file name -> text
        self.raw_site = None  # bytes, once a byte-level mutation has run
        self.raw_materials = {}
        self.deleted_materials = set()
        self.overrides = []

    def pick_file(self, rng):
        """The site or one of its materials, as (label, SiteText)."""
        choices = [("site.toml", self.site)] + [(f"materials/{name}", text) for name, text in
                                                sorted(self.materials.items())]
        return rng.choice(choices)


def pick_key(rng, document):
    lines = document.key_lines()
    return rng.choice(lines) if lines else None


def mutate_delete_key(rng, case):
    label, document = case.pick_file(rng)
    chosen = pick_key(rng, document)
    if not chosen:
        return f"{label}: no key to delete"
    del document.lines[chosen[0]]
    return f"{label}: deleted key {chosen[1]}"


def mutate_delete_table(rng, case):
    label, document = case.pick_file(rng)
    spans = document.table_spans()
    if not spans:
        return f"{label}: no table to delete"
    start, end = rng.choice(spans)
    name = document.lines[start].strip()
    del document.lines[start:end]
    return f"{label}: deleted table {name}"


def mutate_swap_type(rng, case):
    label, document = case.pick_file(rng)
    chosen = pick_key(rng, document)
    if not chosen:
        return f"{label}: no key to retype"
    value = rng.choice(OTHER_TYPES)
    document.set_value(chosen[0], value)
    return f"{label}: {chosen[1]} = {value!r}"


def mutate_extreme_number(rng, case):
    label, document = case.pick_file(rng)
    chosen = pick_key(rng, document)
    if not chosen:
        return f"{label}: no key for a number"
    value = rng.choice(EXTREME_NUMBERS)
    document.set_value(chosen[0], value)
    return f"{label}: {chosen[1]} = {value}"


def mutate_edge_value(rng, case):
    """A value at the far end of its allowed range, added or replaced, in the file that holds it."""
    key = rng.choice(sorted(EDGE_VALUES))
    value = rng.choice(EDGE_VALUES[key])
    table, leaf = key.rsplit(".", 1)
    if key.startswith("material."):
        if not case.materials:
            return "no material file for an edge value"
        name = rng.choice(sorted(case.materials))
        document, label = case.materials[name], f"materials/{name}"
    else:
        document, label = case.site, "site.toml"
    for index, path, _ in document.key_lines():
        if path == key:
            document.set_value(index, value)
            return f"{label}: {key} = {value} (edge of its range)"
    header = next((i for i, line in enumerate(document.lines) if line.strip() == f"[{table}]"), None)
    if header is None:
        document.lines += ["", f"[{table}]", f"{leaf} = {value}"]
    else:
        document.lines.insert(header + 1, f"{leaf} = {value}")
    return f"{label}: added {key} = {value} (edge of its range)"


def mutate_duplicate(rng, case):
    label, document = case.pick_file(rng)
    spans = document.table_spans()
    if spans and rng.random() < 0.6:
        start, end = rng.choice(spans)
        document.lines += [""] + document.lines[start:end]
        return f"{label}: duplicated table {document.lines[start].strip()}"
    chosen = pick_key(rng, document)
    if not chosen:
        return f"{label}: nothing to duplicate"
    document.lines.insert(chosen[0] + 1, document.lines[chosen[0]])
    return f"{label}: duplicated key {chosen[1]}"


def mutate_unicode(rng, case):
    label, document = case.pick_file(rng)
    chosen = pick_key(rng, document)
    if not chosen:
        return f"{label}: no key for unicode"
    kind = rng.randrange(3)
    if kind == 0:
        value = rng.choice(UNICODE_TEXTS)
        document.set_value(chosen[0], value)
        return f"{label}: {chosen[1]} = {value!r}"
    if kind == 1:
        line = document.lines[chosen[0]]
        at = rng.randrange(len(line) + 1)
        insert = rng.choice(["\u00e9", "\u4e2d", "\U0001F5FB", "\u200b", "\u202e", "\ufeff", "\u0301"])
        document.lines[chosen[0]] = line[:at] + insert + line[at:]
        return f"{label}: inserted {insert!r} at column {at} of line {chosen[0] + 1}"
    bad = rng.choice(INVALID_UTF8)
    document.lines[chosen[0]] = document.lines[chosen[0]] + "\udcff"  # placeholder replaced when written
    case.invalid_utf8 = getattr(case, "invalid_utf8", []) + [(label, bad)]
    return f"{label}: invalid UTF-8 {bad!r} at the end of line {chosen[0] + 1}"


def mutate_long(rng, case):
    label, document = case.pick_file(rng)
    length = rng.choice([300, 5000, 100000, 1000000])
    kind = rng.randrange(6)
    if kind == 0:
        chosen = pick_key(rng, document)
        if not chosen:
            return f"{label}: no key for a long string"
        document.set_value(chosen[0], '"' + "x" * length + '"')
        return f"{label}: {chosen[1]} = a string of {length} characters"
    if kind == 1:
        chosen = pick_key(rng, document)
        if not chosen:
            return f"{label}: no key for a long number text"
        document.set_value(chosen[0], '"' + "1" * length + '"')
        return f"{label}: {chosen[1]} = a quoted number of {length} digits"
    if kind == 2:
        chosen = pick_key(rng, document)
        if not chosen:
            return f"{label}: no key for a long number"
        digits = "1" * length if rng.random() < 0.5 else "0." + "0" * length + "1"
        document.set_value(chosen[0], digits)
        return f"{label}: {chosen[1]} = an unquoted number of {length} digits"
    if kind == 3:
        document.lines.append("k" * length + " = 1")
        return f"{label}: a key {length} characters long"
    if kind == 4:
        document.lines.append("[" + ".".join(["t"] * (length // 2)) + "]")
        return f"{label}: a table header of {length // 2} dotted parts"
    document.lines.insert(rng.randrange(len(document.lines) + 1), "# " + "c" * length)
    return f"{label}: a comment line of {length} characters"


def mutate_nesting(rng, case):
    label, document = case.pick_file(rng)
    chosen = pick_key(rng, document)
    if not chosen:
        return f"{label}: no key to nest"
    depth = rng.choice([100, 10000, 100000])
    if rng.random() < 0.5:
        value = "[" * depth + "1" + "]" * depth
        what = "arrays"
    else:
        value = "{ a = " * depth + "1" + " }" * depth
        what = "inline tables"
    document.set_value(chosen[0], value)
    return f"{label}: {chosen[1]} = {what} nested {depth} deep"


def mutate_material_reference(rng, case):
    value = rng.choice(MATERIAL_REFERENCES)
    for index, path, _ in case.site.key_lines():
        if path == "step.material":
            case.site.set_value(index, value)
            return f"site.toml: step.material = {value[:60]!r}"
    case.site.lines += ["[step]", f"material = {value}"]
    return f"site.toml: added [step] material = {value[:60]!r}"


def mutate_delete_material(rng, case):
    if not case.materials:
        return "no material file to delete"
    name = rng.choice(sorted(case.materials))
    case.deleted_materials.add(name)
    return f"deleted materials/{name}"


def mutate_override(rng, case):
    keys = schema_keys()
    kind = rng.randrange(8)
    key = rng.choice(keys)
    if key.startswith("material.") is False and rng.random() < 0.2:
        key = "material." + key.split(".", 1)[1]
    if kind == 0:
        value = rng.choice(["abc", "", "nan", "inf", "-inf", "-0", "1e308", "1e-320", "[1,2]", "{a=1}",
                            "true", "\"\"", "'x'", "\"unterminated", "1979-05-27", "0,5", "30%", "=", "==",
                            "99999999999999999999999", "1e400", "0x10", "\\u0000"])
        override = f"{key}={value}"
    elif kind == 1:
        override = f"{key}={rng.choice(EXTREME_NUMBERS)}"
    elif kind == 2:
        edge_key = rng.choice(sorted(EDGE_VALUES))
        override = f"{edge_key}={rng.choice(EDGE_VALUES[edge_key])}"
    elif kind == 3:
        override = rng.choice(["step.height_m=abc", "=1", "=", "", "noequals", "step.=1", ".=1", "step..height_m=1",
                               "material.=1", "material=1", "step=1", "site.kind=other", " step.height_m = 0.5 ",
                               "step.height_m=1=2", "STEP.HEIGHT_M=1", "step.height_m=\x01"])
    elif kind == 4:
        override = f"{key}=" + "9" * rng.choice([400, 5000, 100000])
    elif kind == 5:
        override = f"{key}=\"" + "x" * rng.choice([400, 100000]) + "\""
    elif kind == 6:
        override = "k" * rng.choice([300, 20000]) + "=1"
    else:
        override = f"{key}=" + rng.choice(["\u00e9", "\U0001F5FB", "\u202e1", "\ufeff1", "1\u00a0"])
    case.overrides.append(override)
    return f"--set {override[:80]!r}"


TEXT_MUTATIONS = [
    (mutate_delete_key, 3), (mutate_delete_table, 1), (mutate_swap_type, 3), (mutate_extreme_number, 3),
    (mutate_edge_value, 4), (mutate_duplicate, 1), (mutate_unicode, 2), (mutate_long, 2), (mutate_nesting, 1),
    (mutate_material_reference, 1), (mutate_delete_material, 1), (mutate_override, 3),
]


def truncate(rng, data):
    at = rng.randrange(len(data) + 1) if data else 0
    return data[:at], f"truncated at byte {at} of {len(data)}"


def insert_garbage(rng, data):
    at = rng.randrange(len(data) + 1)
    garbage = bytes(rng.randrange(256) for _ in range(rng.choice([1, 4, 64, 1024])))
    return data[:at] + garbage + data[at:], f"{len(garbage)} random bytes inserted at byte {at}"


def encode(document, case, label):
    text = document.text()
    data = text.encode("utf-8", "surrogateescape")
    for target, bad in getattr(case, "invalid_utf8", []):
        if target == label:
            data = data.replace(b"\xff", bad, 1)
    return data


def make_case(seed, number, work):
    """Writes case `number` into work/case_NNNN; returns (folder, overrides, mutations)."""
    rng = random.Random(f"runout-fuzz-{seed}-{number}")
    source = rng.choice(good_sites())
    folder = work / f"case_{number:04d}"
    site_text = (source / "site.toml").read_text(encoding="utf-8")
    materials = {}
    reference = material_reference(site_text)
    referenced = find_material(source, reference)
    if referenced is not None:
        materials[f"{reference}.toml" if "/" not in reference and not reference.endswith(".toml")
                  else referenced.name] = referenced.read_text(encoding="utf-8")
    # A second material, so that a redirected step.material and material overrides have a target.
    spare = rng.choice(sorted((REPO / "materials").glob("*.toml")))
    materials.setdefault(spare.name, spare.read_text(encoding="utf-8"))
    case = Case(folder, site_text, materials)
    mutations = [f"from {source.relative_to(REPO)}"]
    functions, weights = zip(*TEXT_MUTATIONS)
    for _ in range(rng.choice([1, 1, 2, 2, 3, 4])):
        mutation = rng.choices(functions, weights)[0]
        mutations.append(mutation(rng, case))

    folder.mkdir(parents=True)
    (folder / "materials").mkdir()
    files = {"site.toml": encode(case.site, case, "site.toml")}
    for name, document in case.materials.items():
        if name not in case.deleted_materials:
            files[f"materials/{name}"] = encode(document, case, f"materials/{name}")
    # Byte-level damage last, to one file: truncation or binary garbage.
    if rng.random() < 0.3:
        label = rng.choice(sorted(files))
        damage = truncate if rng.random() < 0.5 else insert_garbage
        files[label], what = damage(rng, files[label])
        mutations.append(f"{label}: {what}")
    for label, data in files.items():
        (folder / label).write_bytes(data)
    return folder, case.overrides, mutations


def run_case(runout, folder, overrides, timeout):
    command = [str(runout), "check", str(folder)]
    for override in overrides:
        command += ["--set", override]
    started = time.monotonic()
    try:
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                                stdin=subprocess.DEVNULL)
        status, out, err = result.returncode, result.stdout, result.stderr
    except subprocess.TimeoutExpired as expired:
        status, out, err = None, expired.stdout or b"", expired.stderr or b""
    elapsed = time.monotonic() - started
    stderr_text = err.decode("utf-8", "replace")
    if status is None:
        problem = f"timeout after {timeout} s"
    elif status < 0:
        problem = f"signal {-status}"
    elif any(marker in stderr_text for marker in SANITIZER_MARKERS):
        problem = f"sanitizer report (status {status})"
    elif status not in (0, 2):
        problem = f"status {status}"
    elif status == 2 and not stderr_text.strip():
        problem = "status 2 with an empty stderr"
    elif status == 0 and not out.strip():
        problem = "status 0 with an empty stdout"
    else:
        problem = None
    return command, status, out, err, elapsed, problem


def keep_failure(keep, folder, command, status, out, err, mutations, problem):
    target = keep / folder.name
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(folder, target, symlinks=True)
    (target / "stdout.txt").write_bytes(out)
    (target / "stderr.txt").write_bytes(err)
    replay = [command[0], "check", "."] + command[3:]
    (target / "reproduce.sh").write_text(
        "#!/bin/sh\n# " + problem + "\ncd \"$(dirname \"$0\")\" && exec " + " ".join(shlex.quote(a) for a in replay) + "\n",
        encoding="utf-8", errors="surrogateescape")
    (target / "mutations.txt").write_text("\n".join(mutations) + f"\nstatus: {status}\nproblem: {problem}\n",
                                          encoding="utf-8", errors="backslashreplace")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runout", type=Path, help="the runout executable (a sanitizer build, ideally)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the whole run (default 1)")
    parser.add_argument("--count", type=int, default=200, help="number of mutated sites (default 200)")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds allowed per check (default 60)")
    parser.add_argument("--jobs", type=int, default=1, help="checks run at once (default 1)")
    parser.add_argument("--keep", type=Path, help="folder for the failing cases (default: a new temporary one)")
    parser.add_argument("--work", type=Path, help="folder for the generated cases (default: temporary, removed)")
    parser.add_argument("--only", type=int, action="append", help="run only this case number (repeatable)")
    parser.add_argument("--verbose", action="store_true", help="one line per case")
    args = parser.parse_args()
    if not os.access(args.runout, os.X_OK):
        parser.error(f"{args.runout} is not an executable")
    if not good_sites():
        parser.error(f"no good sites found under {REPO}")

    work = args.work or Path(tempfile.mkdtemp(prefix="runout-fuzz-"))
    if args.work and work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True, exist_ok=True)
    keep = args.keep or Path(tempfile.mkdtemp(prefix="runout-fuzz-failures-"))
    keep.mkdir(parents=True, exist_ok=True)
    numbers = args.only or list(range(args.count))

    started = time.monotonic()
    cases = [(number,) + make_case(args.seed, number, work) for number in numbers]
    by_status = {}
    failures = []
    slowest = (0.0, None)
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {pool.submit(run_case, args.runout, folder, overrides, args.timeout): (number, folder, mutations)
                   for number, folder, overrides, mutations in cases}
        for future in concurrent.futures.as_completed(futures):
            number, folder, mutations = futures[future]
            command, status, out, err, elapsed, problem = future.result()
            label = "timeout" if status is None else str(status)
            by_status[label] = by_status.get(label, 0) + 1
            slowest = max(slowest, (elapsed, folder.name))
            if args.verbose:
                first = (err or out).decode("utf-8", "replace").strip().split("\n")[0][:150]
                print(f"{folder.name}: {label} {elapsed:.1f} s {problem or ''} | {'; '.join(mutations[1:])[:200]} | {first}")
            if problem:
                failures.append((folder.name, problem, mutations))
                keep_failure(keep, folder, command, status, out, err, mutations, problem)
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)

    total = time.monotonic() - started
    print(f"fuzz_sites: seed {args.seed}, {len(numbers)} mutated sites, {total:.0f} s "
          f"(slowest check {slowest[0]:.1f} s, {slowest[1]})")
    print("  by exit status: " + ", ".join(f"{status}: {count}" for status, count in
                                            sorted(by_status.items(), key=lambda item: item[0])))
    if failures:
        print(f"  FAILED: {len(failures)} case(s); kept in {keep}")
        for name, problem, mutations in sorted(failures):
            print(f"    {name}: {problem}: {'; '.join(mutations)[:300]}")
        return 1
    print("  no crash, no sanitizer report, no status other than 0 or 2: no failing case to keep")
    if not args.keep:
        shutil.rmtree(keep, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
