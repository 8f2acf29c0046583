#!/usr/bin/python3
"""Seed corpora of the fuzz harnesses, from what the project already holds:
config/  every configs/*.toml and every ```toml block of docs/*.md and README.md;
cli/     every command line in docs/*.md and README.md (`stickslip <command> ...`), every line of
         tests/configs.cmake's command list with --config table1.toml, and with configs/table1.toml
         as text after "%%" (fuzz_cli.cpp), one argument per line;
model/   every configs/models/*.toml, every model file in docs/*.md (a ```toml block or an indented
         block that opens with [model] and has states) and every raw string literal of tests/*.cpp
         that is one (R"(...)", R"toml(...)toml").
Arguments with a '/' are dropped (fuzz_cli.cpp skips them); a --config path becomes its file name
when configs/ has that file (the harness runs beside copies of configs/*.toml).

Usage: make_seeds.py SOURCE_DIR OUT_DIR
"""
import glob
import hashlib
import os
import re
import shlex
import sys


def write(folder, text):
    os.makedirs(folder, exist_ok=True)
    name = hashlib.sha1(text.encode()).hexdigest()[:16]
    with open(os.path.join(folder, name), "w") as f:
        f.write(text)


def cli_seed(words, configs):
    out = []
    it = iter(words)
    for w in it:
        if w == "--config":
            path = next(it, "")
            if os.path.basename(path) in configs:
                out += [w, os.path.basename(path)]
            continue
        if "/" in w:
            w = os.path.basename(w.rstrip("/")) or "out"
        out.append(w)
    return "\n".join(out)


def main():
    src, out = sys.argv[1], sys.argv[2]
    configs = {os.path.basename(p) for p in glob.glob(os.path.join(src, "configs", "*.toml"))}
    docs = sorted(glob.glob(os.path.join(src, "docs", "*.md"))) + [os.path.join(src, "README.md")]
    n_config = n_cli = n_model = 0
    for p in sorted(glob.glob(os.path.join(src, "configs", "*.toml"))):
        write(os.path.join(out, "config"), open(p).read())
        n_config += 1
    for p in sorted(glob.glob(os.path.join(src, "configs", "models", "*.toml"))):
        write(os.path.join(out, "model"), open(p).read())
        n_model += 1
    model_files = []
    for p in docs:
        text = open(p).read()
        model_files += re.findall(r"```toml\n(.*?)```", text, re.S)
        # Indented code blocks (4 spaces), unindented.
        for block in re.findall(r"(?:^    .*\n|^\n)+", text, re.M):
            model_files.append("\n".join(l[4:] for l in block.splitlines()).strip() + "\n")
    for p in sorted(glob.glob(os.path.join(src, "tests", "*.cpp"))):
        model_files += [m[1] for m in re.findall(r'R"(\w*)\((.*?)\)\1"', open(p).read(), re.S)]
    for text in model_files:
        if text.lstrip().startswith("[model]") and "states" in text:
            write(os.path.join(out, "model"), text)
            n_model += 1
    line_re = re.compile(r"^\s*(?:\./build/)?stickslip ([a-z].*?)\s*$")
    span_re = re.compile(r"`(?:\./build/)?stickslip ([^`]+)`")
    for p in docs:
        text = open(p).read()
        for block in re.findall(r"```toml\n(.*?)```", text, re.S):
            write(os.path.join(out, "config"), block)
            n_config += 1
        lines = [m.group(1) for m in map(line_re.match, text.splitlines()) if m]
        lines += span_re.findall(text)
        for line in lines:
            line = line.replace("[", "").replace("]", "").replace("|", " ")
            try:
                words = shlex.split(line)
            except ValueError:
                continue
            write(os.path.join(out, "cli"), cli_seed(words, configs))
            n_cli += 1
    cmake = open(os.path.join(src, "tests", "configs.cmake")).read()
    table1 = open(os.path.join(src, "configs", "table1.toml")).read()
    for cmd in re.findall(r'^\s*"([a-z-]+[^"]*)"', cmake, re.M):
        write(os.path.join(out, "cli"), "\n".join(shlex.split(cmd) + ["--config", "table1.toml"]))
        # The same with the config as text after %% (fuzz_cli.cpp writes it to fuzz.toml).
        write(os.path.join(out, "cli"),
              "\n".join(shlex.split(cmd) + ["--config", "fuzz.toml"]) + "\n%%\n" + table1)
        n_cli += 2
    print(f"make_seeds: {n_config} config seeds, {n_cli} command lines, {n_model} model files into {out}")


if __name__ == "__main__":
    main()
