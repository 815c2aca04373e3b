#!/usr/bin/env python3
"""Prints one line "KEY FILE" per translation unit of BUILD/compile_commands.json whose file
matches REGEX, for tests/check_tidy.sh's cache of clean clang-tidy results.

KEY is the SHA-256 of what clang-tidy's verdict on the file depends on: the clang-tidy version,
the root .clang-tidy, the compile command and the preprocessed translation unit (every header it
includes, as clang sees it). The source root is replaced by a placeholder first, so two clones
of the same tree give the same keys. A file whose preprocessing fails gets no key (it is checked).

usage: tidy_keys.py SOURCE_ROOT BUILD_DIR REGEX TIDY_BINARY [JOBS]
"""
import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import shutil
import subprocess
import sys


def preprocessor_argv(entry, clangxx):
    argv = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
    out, skip = [], False
    for a in argv[1:]:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a == "-c":
            continue
        out.append(a)
    # -P drops the line markers (absolute paths); the text of every included file stays.
    return [clangxx, "-E", "-P", "-Wno-unknown-warning-option"] + out


def main():
    root, build, regex, tidy = sys.argv[1:5]
    jobs = int(sys.argv[5]) if len(sys.argv) > 5 else 2
    clangxx = shutil.which("clang++") or shutil.which("clang++-14") or shutil.which("c++")
    with open(os.path.join(build, "compile_commands.json")) as f:
        entries = [e for e in json.load(f) if re.search(regex, e["file"])]
    base = hashlib.sha256()
    base.update(subprocess.run([tidy, "--version"], capture_output=True).stdout)
    with open(os.path.join(root, ".clang-tidy"), "rb") as f:
        base.update(f.read())

    def key(entry):
        cmd = preprocessor_argv(entry, clangxx)
        done = subprocess.run(cmd, cwd=entry["directory"], capture_output=True)
        if done.returncode != 0:
            return None
        h = base.copy()
        h.update(" ".join(cmd[4:]).replace(root, "@ROOT@").encode())
        h.update(done.stdout.replace(root.encode(), b"@ROOT@"))
        return h.hexdigest()

    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for entry, k in zip(entries, pool.map(key, entries)):
            if k:
                print(k, entry["file"])


if __name__ == "__main__":
    main()
