"""Every reference to a section of a markdown page, written `<page>.md "<section>"` (or with a comma
or a parenthesis between), anywhere in the repository's sources, scripts and pages, must name a
heading of that page or one of its bold run-in titles (`**Title.**`), or their first words. A page renamed or a
section retitled otherwise leaves comments pointing nowhere.

    section_references.py SOURCE_DIR
"""
import os
import re
import subprocess
import sys

root = sys.argv[1]
files = subprocess.run(["git", "-C", root, "ls-files"], capture_output=True, text=True, check=True).stdout.split()
if not files:  # outside git: every text file under the source folder
    files = [os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs]
REF = re.compile(r'([A-Za-z0-9_./-]+\.md),?\s*\(?"([A-Za-z][^"\n]*)"')
titles = {}


def titles_of(page):
    if page not in titles:
        path = os.path.join(root, page)
        found = set()
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                for line in f:
                    m = re.match(r"#+\s+(.*?)\s*$", line)
                    if m:
                        found.add(m.group(1).strip("`"))
                    for bold in re.findall(r"\*\*([^*]+?)\*\*", line):
                        found.add(bold.rstrip(".:").strip())
        titles[page] = found if os.path.exists(path) else None
    return titles[page]


broken = []
checked = 0
for rel in files:
    path = os.path.join(root, rel)
    if not os.path.isfile(path) or rel.startswith("bench/results/") and not rel.endswith(".md"):
        continue
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (UnicodeDecodeError, OSError):
        continue
    # comments wrap: join a line's continuation (a comment marker and spaces) to its start
    flat = re.sub(r"\n\s*(?://+|#+|\*)?\s*", " ", text)
    for page, section in REF.findall(flat):
        candidates = [os.path.normpath(os.path.join(os.path.dirname(rel), page)), os.path.normpath(page)]
        page_path = next((c for c in candidates if titles_of(c) is not None), None)
        checked += 1
        if page_path is None:
            broken.append(f'{rel}: {page} "{section}": no such page')
        elif not any(t == section or t.startswith(section + " ") for t in titles_of(page_path)):
            broken.append(f'{rel}: {page} "{section}": no such heading or bold title in {page_path}')
print(f"{checked} section references checked")
for b in broken:
    print("  " + b)
sys.exit(1 if broken else 0)
