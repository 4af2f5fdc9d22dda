#!/usr/bin/env python3
"""Golden outputs of asmc (docs/golden.md): run each case of proofs_tests/golden/cases.tsv,
reduce its outputs to a digest (one fact per line) and compare it with the stored digest
proofs_tests/golden/<case>.digest, or rewrite that digest (--update).

Facts are `file<TAB>key<TAB>value`. Integers and text compare exactly; floating-point values
within the relative tolerance of their file kind (TOLERANCE below, documented in docs/golden.md).
No case argument reaches a shell: each case line is split with shlex and run as an argv list.
"""
import argparse
import array
import csv
import hashlib
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent
GOLDEN = SRC / "proofs_tests" / "golden"
CASES = GOLDEN / "cases.tsv"

# relative tolerance per file kind; CSV columns relative to the column's largest magnitude
TOLERANCE = {"csv": 1e-6, "json": 1e-6, "text": 1e-6, "exit": 0.0}
ABSOLUTE = 1e-12  # below this, any two floats agree (values that are zero up to rounding)
# entries that describe the run (timing, threads, where it wrote), not its result
VOLATILE_KEYS = {"wall_time_s", "seconds", "threads", "wall_seconds", "elapsed"}
VOLATILE_TEXT = re.compile(r"wall|seconds|thread|elapsed", re.IGNORECASE)
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf|nan")
# a duration as asmc's one-line summaries print it: "..., 0.28 s)" (verify)
DURATION = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)? s\)")
MAX_LISTED_NUMBERS = 300  # larger text files: count, min, max, mean of their numbers
PNG = b"\x89PNG\r\n\x1a\n"


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    return str(v)


def normalize(text, out):
    """Paths that depend on where the case ran: its output folder, the case folder (which
    holds the documented examples it runs) and the repository."""
    text = text.replace(str(out), "{out}").replace(str(Path(out).parent), "{case}")
    return text.replace(str(SRC), "{src}")


def number(cell):
    try:
        return float(cell)
    except ValueError:
        return None


def csv_facts(name, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [(name, "rows", 0)]
    header, data = rows[0], rows[1:]
    facts = [(name, "header", ",".join(header)), (name, "rows", len(data))]
    for j, col in enumerate(header):
        if col in VOLATILE_KEYS:
            continue
        cells = [r[j] if j < len(r) else "" for r in data]
        values = [number(c) for c in cells]
        key = col or str(j)
        if not cells:
            continue
        if any(v is None for v in values):
            digest = hashlib.sha1("\n".join(cells).encode()).hexdigest()[:16]
            facts.append((name, key + ".text_sha1", digest))
        elif all(re.fullmatch(r"-?\d+", c) for c in cells):
            ints = [int(c) for c in cells]
            facts += [(name, key + ".min", min(ints)), (name, key + ".max", max(ints)),
                      (name, key + ".sum", sum(ints))]
        else:
            finite = [v for v in values if math.isfinite(v)]
            facts.append((name, key + ".nonfinite", len(values) - len(finite)))
            if finite:
                facts += [(name, key + ".absmax", max(abs(v) for v in finite)),
                          (name, key + ".first", values[0]), (name, key + ".last", values[-1]),
                          (name, key + ".min", min(finite)), (name, key + ".max", max(finite)),
                          (name, key + ".mean", sum(finite) / len(finite))]
    return facts


def json_leaves(prefix, value, out):
    if isinstance(value, dict):
        for k in sorted(value):
            if k not in VOLATILE_KEYS:
                yield from json_leaves(prefix + "." + k if prefix else k, value[k], out)
    elif isinstance(value, list):
        yield (prefix + ".length", len(value))
        for i, v in enumerate(value):
            yield from json_leaves(f"{prefix}[{i}]", v, out)
    elif isinstance(value, str):
        yield (prefix, json.dumps(normalize(value, out)))
    elif value is None:
        yield (prefix, "null")
    else:
        yield (prefix, value)


def json_facts(name, path, out):
    with open(path) as f:
        data = json.load(f)
    leaves = list(json_leaves("", data, out))
    if len(leaves) > 2000:  # large arrays of results: their length and a numeric summary
        nums = [v for _, v in leaves if isinstance(v, float)]
        texts = "\n".join(f"{k}={v}" for k, v in leaves if not isinstance(v, float))
        facts = [(name, "leaves", len(leaves)),
                 (name, "skeleton_sha1", hashlib.sha1(texts.encode()).hexdigest()[:16])]
        return facts + number_summary(name, nums)
    return [(name, k, v) for k, v in leaves]


def number_summary(name, nums):
    finite = [v for v in nums if math.isfinite(v)]
    facts = [(name, "numbers", len(nums)), (name, "numbers.nonfinite", len(nums) - len(finite))]
    if finite:
        facts += [(name, "numbers.absmax", max(abs(v) for v in finite)),
                  (name, "numbers.min", min(finite)), (name, "numbers.max", max(finite)),
                  (name, "numbers.mean", sum(finite) / len(finite))]
    return facts


def text_facts(name, path, out):
    lines = [normalize(l, out) for l in Path(path).read_text(errors="replace").splitlines()]
    lines = [DURATION.sub("<duration> s)", l) for l in lines if not VOLATILE_TEXT.search(l)]
    skeleton = "\n".join(NUMBER.sub("#", l) for l in lines)
    nums = [float(m) for l in lines for m in NUMBER.findall(l)]
    facts = [(name, "lines", len(lines)),
             (name, "skeleton_sha1", hashlib.sha1(skeleton.encode()).hexdigest()[:16])]
    if len(nums) > MAX_LISTED_NUMBERS:
        return facts + number_summary(name, nums)
    return facts + [(name, f"number[{i}]", v) for i, v in enumerate(nums)]


def png_facts(name, path):
    data = Path(path).read_bytes()
    return [(name, "png", "valid" if data.startswith(PNG) and len(data) > 64 else "INVALID")]


def npy_facts(name, path):
    """A NumPy .npy file of little-endian float64 (map.npy): its shape and its numbers."""
    data = Path(path).read_bytes()
    if not data.startswith(b"\x93NUMPY") or len(data) < 10:
        return [(name, "npy", "INVALID")]
    header_len = int.from_bytes(data[8:10], "little")
    header = data[10:10 + header_len].decode("latin1").strip()
    shape = re.search(r"'shape': \(([^)]*)\)", header)
    values = array.array("d")
    values.frombytes(data[10 + header_len:])
    facts = [(name, "npy_header", re.sub(r"\s+", " ", header)),
             (name, "npy_shape", shape.group(1) if shape else "?")]
    return facts + number_summary(name, list(values))


def digest(out, exit_code):
    facts = [("-", "exit", exit_code)]
    for path in sorted(p for p in Path(out).rglob("*") if p.is_file()):
        name = str(path.relative_to(out))
        if name.startswith(".asmc-partial"):
            facts.append((name, "staging", "left behind"))
        elif path.suffix == ".csv":
            facts += csv_facts(name, path)
        elif path.suffix == ".json":
            facts += json_facts(name, path, out)
        elif path.suffix == ".png":
            facts += png_facts(name, path)
        elif path.suffix == ".npy":
            facts += npy_facts(name, path)
        elif path.suffix == ".bin":
            facts.append((name, "bytes", path.stat().st_size))
        else:
            facts += text_facts(name, path, out)
    return [f"{f}\t{k}\t{fmt(v)}" for f, k, v in facts]


def read_cases():
    cases = {}
    for line in CASES.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        name, command = line.split("\t", 1)
        if name not in ("skip", "same"):
            cases[name] = command
    return cases


DOCUMENTS = ["README.md"] + sorted(str(p.relative_to(SRC)) for p in (SRC / "docs").glob("*.md"))
DOC_REF = re.compile(r"\{doc:([\w/.-]+\.md)#([\w.-]+)\}")
FENCE = re.compile(r"^```toml[a-z ]*\n(.*?)^```", re.MULTILINE | re.DOTALL)
NAME_LINE = re.compile(r'^name\s*=\s*"([^"]+)"', re.MULTILINE)


def doc_examples(document):
    """The ```toml blocks of a document as {reference: text}; a block is referred to by its
    name = "..." line, or by its 1-based position among the ```toml blocks when it has none."""
    blocks = {}
    for i, m in enumerate(FENCE.finditer((SRC / document).read_text()), 1):
        name = NAME_LINE.search(m.group(1))
        ref = name.group(1) if name and name.group(1) not in blocks else str(i)
        blocks[ref] = m.group(1)
    return blocks


class CaseError(Exception):
    pass


def expand(arg, out):
    """One argument of a case: {src}, {out}, and {doc:FILE.md#NAME} (the documented example,
    written to a file of its own; a missing document or example fails the case)."""
    def example(m):
        document, ref = m.group(1), m.group(2)
        if not (SRC / document).is_file():
            raise CaseError(f"{{doc:{document}#{ref}}}: no document {document}")
        blocks = doc_examples(document)
        if ref not in blocks:
            raise CaseError(f"{{doc:{document}#{ref}}}: no ```toml example {ref} in {document} "
                            f"(it has {', '.join(blocks) or 'none'})")
        path = out / f"example-{ref}.toml"
        path.write_text(blocks[ref])
        return str(path)
    arg = DOC_REF.sub(example, arg)
    return arg.replace("{src}", str(SRC)).replace("{out}", str(out / "files"))


def run_case(asmc, name, command, work):
    out = work / name
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    argv = [str(Path(asmc).resolve())] + [expand(a, out) for a in shlex.split(command)]
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=out, timeout=900)
    files = out / "files"
    files.mkdir(exist_ok=True)
    if r.stdout:
        (files / "stdout.txt").write_bytes(r.stdout)
    return digest(files, r.returncode), r


def kind(fact_file):
    if fact_file == "-":
        return "exit"
    suffix = Path(fact_file).suffix
    return {".csv": "csv", ".json": "json"}.get(suffix, "text")


def as_float(v):
    try:
        return float(v)
    except ValueError:
        return None


def compare(stored, found):
    """The differences between two digests, one message per fact."""
    def table(lines):
        return {tuple(l.split("\t")[:2]): l.split("\t", 2)[2] for l in lines}
    a, b = table(stored), table(found)
    problems = [f"missing: {k[0]} {k[1]} (stored {a[k]})" for k in a if k not in b]
    problems += [f"new: {k[0]} {k[1]} = {b[k]}" for k in b if k not in a]
    for k in a.keys() & b.keys():
        x, y = a[k], b[k]
        if x == y:
            continue
        fx, fy = as_float(x), as_float(y)
        is_int = re.fullmatch(r"-?\d+", x) and re.fullmatch(r"-?\d+", y)
        if fx is None or fy is None or is_int or not (math.isfinite(fx) and math.isfinite(fy)):
            problems.append(f"differs: {k[0]} {k[1]}: stored {x}, found {y}")
            continue
        scale = max(abs(fx), abs(fy))
        column = k[1].rsplit(".", 1)[0]
        if kind(k[0]) == "csv" and (k[0], column + ".absmax") in a:
            scale = max(scale, abs(float(a[(k[0], column + ".absmax")])))
        if abs(fx - fy) > TOLERANCE[kind(k[0])] * scale + ABSOLUTE:
            problems.append(f"differs: {k[0]} {k[1]}: stored {x}, found {y} "
                            f"(relative {abs(fx - fy) / scale:.3g} > {TOLERANCE[kind(k[0])]})")
    return sorted(problems)


def coverage():
    """Scenario files under scenarios/ and ```toml examples of README.md and docs/*.md that
    no case runs and no `skip` line names."""
    text = CASES.read_text()
    named = set(re.findall(r"scenarios/[\w/.-]+\.toml", text))
    skipped_dirs = set(re.findall(r"^skip\t(scenarios/[\w/-]+/)\*", text, re.MULTILINE))
    missing = []
    for p in sorted((SRC / "scenarios").rglob("*.toml")):
        rel = str(p.relative_to(SRC))
        if rel not in named and not any(rel.startswith(d) for d in skipped_dirs):
            missing.append(rel)
    examples = {f"{d}#{r}" for d, r in DOC_REF.findall(text)}
    examples |= set(re.findall(r"^skip\t([\w/.-]+\.md#[\w.-]+)\t", text, re.MULTILINE))
    for document in DOCUMENTS:
        missing += [f"{document}#{ref}" for ref in doc_examples(document)
                    if f"{document}#{ref}" not in examples and f"{document}#{ref}" not in
                    same_as_file(text)]
    for ref, file in same_as_file(text).items():  # `same` lines: the text must be the file's
        document, name = ref.split("#")
        block = doc_examples(document).get(name) if (SRC / document).is_file() else None
        if block is None or not (SRC / file).is_file() or block != (SRC / file).read_text():
            missing.append(f"{ref}: not the text of {file} (its `same` line says it is)")
    return missing


def same_as_file(text):
    """`same<TAB>doc.md#ref<TAB>file` lines: the documented example is that file, word for
    word, so the file's case pins its outputs."""
    return dict(re.findall(r"^same\t([\w/.-]+\.md#[\w.-]+)\t([\w/.-]+)$", text, re.MULTILINE))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--asmc", required=True, help="the asmc binary")
    ap.add_argument("--update", action="store_true", help="rewrite the stored digests")
    ap.add_argument("--coverage", action="store_true",
                    help="only check that every scenario file and documented example has a case or a skip line")
    ap.add_argument("--work", help="scratch folder (default: a temporary one)")
    ap.add_argument("cases", nargs="*", help="case names (default: all)")
    args = ap.parse_args()
    if args.coverage:
        missing = coverage()
        for m in missing:
            print(f"golden: {m}" if ": " in m else
                  f"golden: {m}: no case in {CASES.relative_to(SRC)} and no skip line")
        return 1 if missing else 0
    cases = read_cases()
    names = args.cases or list(cases)
    unknown = [n for n in names if n not in cases]
    if unknown:
        print(f"golden: unknown case(s) {', '.join(unknown)} (see {CASES})", file=sys.stderr)
        return 2
    work = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="asmc-golden-"))
    failed = 0
    for name in names:
        try:
            found, r = run_case(args.asmc, name, cases[name], work)
        except CaseError as e:
            print(f"golden: {name}: {e}")
            failed += 1
            continue
        stored_file = GOLDEN / f"{name}.digest"
        header = f"# golden digest (scripts/golden.sh, docs/golden.md): asmc {cases[name]}\n"
        if args.update:
            stored_file.write_text(header + "\n".join(found) + "\n")
            print(f"golden: {name}: wrote {stored_file.relative_to(SRC)} ({len(found)} facts)")
            continue
        if not stored_file.exists():
            print(f"golden: {name}: no stored digest {stored_file.relative_to(SRC)} "
                  f"(scripts/golden.sh --update {name})")
            failed += 1
            continue
        stored = [l for l in stored_file.read_text().splitlines() if l and not l.startswith("#")]
        problems = compare(stored, found)
        if problems:
            failed += 1
            print(f"golden: {name}: {len(problems)} differences from {stored_file.name}:")
            for p in problems[:40]:
                print("  " + p)
            if r.stderr:
                print("  stderr: " + r.stderr.decode(errors="replace")[-2000:])
        else:
            print(f"golden: {name}: {len(found)} facts as stored")
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
