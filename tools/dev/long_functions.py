#!/usr/bin/env python3
"""The longest functions in src/ (lines from the signature's first line to the closing
brace), longest first: a review aid for the rule that no function runs past 80 lines.

A function is a brace opened at namespace level (not a namespace, class, struct, enum or
union) after a parameter list, the signature on one line or several; strings, characters
and comments are skipped when braces are counted.

usage: tools/dev/long_functions.py [COUNT]   (default 20; run from the repository root)
"""
import glob
import re
import sys


def code_only(text):
    """The text with comments, strings and character literals blanked (lines kept)."""
    return re.sub(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'',
                  lambda m: re.sub(r'[^\n]', ' ', m.group(0)), text, flags=re.S)


def functions(path):
    text = code_only(open(path, encoding="utf-8").read())
    lines = text.split("\n")
    out = []
    depth = 0                # braces of namespaces (and extern blocks) around here
    stack = []               # what each open brace is: "ns" or "other"
    statement_start = 0      # the line where the current declaration began
    for n, line in enumerate(lines):
        for i, ch in enumerate(line):
            if ch == "{":
                head = " ".join(l.strip() for l in lines[statement_start:n + 1])
                head = head[: len(head) - (len(line) - i)]
                if all(kind == "ns" for kind in stack):
                    if re.search(r'\b(namespace|extern\s+"C")\b', head) or not head.strip():
                        stack.append("ns")
                    elif re.search(r"\b(class|struct|enum|union)\b[^(]*$", head) or "(" not in head:
                        stack.append("other")
                    else:
                        stack.append(("fn", statement_start))
                else:
                    stack.append("other")
            elif ch == "}":
                kind = stack.pop() if stack else "ns"
                if isinstance(kind, tuple):
                    out.append((n - kind[1] + 1, path, kind[1] + 1, lines[kind[1]].strip()[:90]))
                if all(k == "ns" for k in stack):
                    statement_start = n + 1
            elif ch == ";" and all(k == "ns" for k in stack):
                statement_start = n + 1
        if all(k == "ns" for k in stack) and not line.strip():
            statement_start = n + 1
        if all(k == "ns" for k in stack) and line.lstrip().startswith("#"):
            statement_start = n + 1
    return out


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    found = []
    for path in glob.glob("src/**/*.cpp", recursive=True) + glob.glob("src/**/*.hpp", recursive=True):
        if "/glad/" not in path:
            found += functions(path)
    for row in sorted(found, reverse=True)[:count]:
        print(*row)


if __name__ == "__main__":
    main()
