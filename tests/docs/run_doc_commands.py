#!/usr/bin/env python3
"""Runs every shell command shown in README.md and docs/*.md (the ```sh blocks) and README.md's
Python blocks (the tutorial's scripts), so that the manual cannot drift from the program: a
command that fails, or a rule below that no longer matches any command, fails the test (ctest
docs:commands).

The commands run in order, README.md first and then docs/*.md by name, in one scratch directory
that looks like the source tree from its root: `build/bin/biped` and `build/python` are the build
under test, `biped` on the PATH is the same program, the source folders the commands read
(biped, controllers, experiments, gaits, scripts, tests) are links, and what they write (out/,
run/, walk/, docs/figures/...) stays in the scratch directory. A few commands are skipped, each
for its reason, and a few are shortened (a shorter duration, a shard of a sweep) where running
them in full would take minutes; the rules say which.

    tests/docs/run_doc_commands.py --source-dir SRC --build-dir BUILD --work DIR [--list]
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import time

# (pattern, reason): commands not run here.
SKIPPED = [
    (r"^scripts/(reproduce|test)\.sh", "the whole pipeline: CI runs it (.ci/run calls scripts/test.sh)"),
    (r"^scripts/(install-deps|build)\.sh", "installing packages and building: what produced the build under test"),
    (r"^cmake -S|^cmake --build", "building: the test runs in the build it tests"),
    (r"^\(?cd build && cpack|cmake --install|apt install|^~/\.local/bin",
     "installing: tests/install installs to a scratch prefix, moves it and runs it, and builds the .deb"),
    (r"<prefix>", "an installed tree's placeholder: tests/install builds the example plugin against the installed package"),
    (r"^ctest", "running the tests: this is one of them"),
    (r"pip install", "installing with pip: tests/install's install:pip_install runs it into a scratch prefix"),
    (r"derive_dynamics\.py( --robot \S+ --out \S+)?$", "writes the committed fixtures; the --check form of the same command runs"),
]

# (pattern, change, reason): commands run shortened; a change starting with a space is appended,
# another replaces the match (re.sub).
SHORTENED = [
    (r"\bbiped reproduce\b(?!.*duration)", " --set duration=0.05 --dpi 30", "the reproduction on 0.05 s of simulated time"),
    (r"bench_python_controller\.py --rounds \d+", "bench_python_controller.py --rounds 1", "one round of the benchmark"),
    (r"python_example\.py --out fig5\.png\s*$", " --duration 0.05", "the example on 0.05 s"),
    (r"sweep experiments/sweeps/observer_\$s\.toml .*--jobs 2", r"\g<0> --shard 1/25", "a shard of each observer sweep"),
]


def commands(path):
    """(line number, command) of every ```sh block of a Markdown file; continuation lines and
    for ... done loops joined, comments dropped."""
    out = []
    in_block = False
    pending, start = "", 0
    with open(path) as f:
        for number, line in enumerate(f, 1):
            stripped = line.rstrip("\n")
            if stripped.startswith("```"):
                in_block = stripped.strip() in ("```sh", "```bash") if not in_block else False
                continue
            if not in_block:
                continue
            text = re.sub(r"\s{2,}#.*$", "", stripped).rstrip()  # an aligned comment
            if not text.strip() or text.strip().startswith("#"):
                continue
            if not pending:
                start = number
            pending += (" " if pending else "") + text.strip()
            if pending.endswith("\\"):
                pending = pending[:-1].rstrip()
                continue
            if re.match(r"^for\b", pending) and not re.search(r"\bdone$", pending):
                pending += ";" if not pending.endswith(("do", ";")) else ""
                continue
            out.append((start, pending.replace("do;", "do")))
            pending = ""
    return out


def python_blocks(path):
    """(line number, text) of every ```python block: README.md's are whole scripts."""
    blocks, lines, start = [], None, 0
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if lines is None and line.strip() == "```python":
                lines, start = [], number
            elif lines is not None and line.strip() == "```":
                blocks.append((start, "".join(lines)))
                lines = None
            elif lines is not None:
                lines.append(line)
    return blocks


def prepare(work, source, build):
    if os.path.exists(work):
        shutil.rmtree(work)
    os.makedirs(os.path.join(work, "build"))
    os.makedirs(os.path.join(work, "docs", "figures"))
    os.symlink(os.path.join(build, "bin"), os.path.join(work, "build", "bin"))
    os.symlink(os.path.join(build, "python"), os.path.join(work, "build", "python"))
    for room in ("biped", "controllers", "experiments", "gaits", "scripts", "tests"):
        os.symlink(os.path.join(source, room), os.path.join(work, room))
    for script in glob.glob(os.path.join(source, "docs", "*.py")):
        shutil.copy(script, os.path.join(work, "docs"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--work", required=True, help="scratch directory (emptied first)")
    parser.add_argument("--list", action="store_true", help="print the commands and what is done with each, run nothing")
    args = parser.parse_args()
    source, build, work = (os.path.abspath(p) for p in (args.source_dir, args.build_dir, args.work))
    files = [os.path.join(source, "README.md")] + sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    if not args.list:
        prepare(work, source, build)
    env = dict(os.environ, PATH=os.path.join(build, "bin") + os.pathsep + os.environ.get("PATH", ""),
               BIPED_DATA_DIR=source, PYTHONDONTWRITEBYTECODE="1")
    used = set()
    failures, ran, skipped = [], 0, 0
    for path in files:
        for number, command in commands(path):
            where = f"{os.path.relpath(path, source)}:{number}"
            skip = next((reason for pattern, reason in SKIPPED if re.search(pattern, command)), None)
            if skip:
                used.add(skip)
                skipped += 1
                print(f"skip  {where}: {command}\n      ({skip})")
                continue
            for pattern, change, reason in SHORTENED:
                if re.search(pattern, command):
                    used.add(reason)
                    command = re.sub(pattern, change, command) if not change.startswith(" ") else command + change
            print(f"run   {where}: {command}", flush=True)
            if args.list:
                continue
            begin = time.monotonic()
            done = subprocess.run(["bash", "-c", command], cwd=work, env=env, capture_output=True, text=True, timeout=600)
            ran += 1
            print(f"      exit {done.returncode}, {time.monotonic() - begin:.1f} s", flush=True)
            if done.returncode != 0:
                failures.append(where)
                print("      " + (done.stdout + done.stderr).strip().replace("\n", "\n      ")[-3000:])
    # README.md's Python blocks are scripts (the tutorial): each runs as a file.
    readme = os.path.join(source, "README.md")
    for number, text in python_blocks(readme):
        where = f"README.md:{number}"
        print(f"run   {where}: the Python block", flush=True)
        if args.list:
            continue
        script = os.path.join(work, f"readme_{number}.py")
        with open(script, "w") as f:
            f.write(text)
        done = subprocess.run(["/usr/bin/python3", script], cwd=work, capture_output=True, text=True, timeout=600,
                              env=dict(env, PYTHONPATH=os.path.join(build, "python")))
        ran += 1
        print(f"      exit {done.returncode}", flush=True)
        if done.returncode != 0:
            failures.append(where)
            print("      " + (done.stdout + done.stderr).strip().replace("\n", "\n      ")[-3000:])
    unused = [r for _, r in SKIPPED if r not in used] + [r for _, _, r in SHORTENED if r not in used]
    for reason in unused:
        print(f"rule matches no command any more (remove it): {reason}")
    print(f"{ran} commands run, {skipped} skipped, {len(failures)} failed" + (": " + ", ".join(failures) if failures else ""))
    return 1 if failures or unused else 0


if __name__ == "__main__":
    sys.exit(main())
