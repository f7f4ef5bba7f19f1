#!/usr/bin/python3
"""No library message writes a command-line flag (core/error.hpp says why).

The library's sources under src/{core,io,body,ranges,dataset,transfer,render} name a caller's
option by its field in backquotes ("pass `resume`"); the command line writes its flags in their
place. This scans every string literal there for "--" followed by a letter and lists each hit.

    messages_name_fields.py SOURCE_DIR
"""

import re
import sys
from pathlib import Path

LIBRARY_MODULES = ("core", "io", "body", "ranges", "dataset", "transfer", "render")
STRING_LITERAL = re.compile(r'"(?:[^"\\\n]|\\.)*"')
FLAG = re.compile(r"--[a-z]")


def code_of(line):
    """The line without a // comment that starts outside a string literal."""
    position = 0
    for literal in STRING_LITERAL.finditer(line):
        comment = line.find("//", position, literal.start())
        if comment >= 0:
            return line[:comment]
        position = literal.end()
    comment = line.find("//", position)
    return line if comment < 0 else line[:comment]


def flags_in(text):
    """(line number, literal) for each string literal of C++ `text` that writes a flag."""
    return [(number, literal.group(0))
            for number, line in enumerate(text.splitlines(), 1)
            for literal in STRING_LITERAL.finditer(code_of(line))
            if FLAG.search(literal.group(0))]


def self_test():
    """The scanner finds a flag in a literal and ignores comments, code and backquoted fields."""
    assert flags_in('fail(where, "pass --resume");') == [(1, '"pass --resume"')]
    assert flags_in('fail(w, "a");  // "--resume" in a comment') == []
    assert flags_in('for (k = n; k > 0; --k) fail(w, "pass `resume`");') == []
    assert flags_in('x = "\\"--out\\"";') == [(1, '"\\"--out\\""')]


def main():
    self_test()
    root = Path(sys.argv[1])
    hits = [f"{path.relative_to(root)}:{number}: {literal}"
            for module in LIBRARY_MODULES
            for path in sorted((root / "src" / module).rglob("*.[ch]pp"))
            for number, literal in flags_in(path.read_text(encoding="utf-8"))]
    for hit in hits:
        print(hit)
    if hits:
        sys.exit(f"{len(hits)} library message(s) write a flag: name the field in backquotes instead "
                 "(core/error.hpp)")
    print("no library message writes a flag")


if __name__ == "__main__":
    main()
