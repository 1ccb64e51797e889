"""
The README and doc/ as a reader uses them: every command line shown runs, every link resolves.

Every line of a code block that starts with ``so3-interp`` (or ``$ so3-interp``, or follows
``&&``) is run as written through ``python -m so3_interp`` from an empty directory with a
``doc/`` folder, so a rename or a changed flag cannot silently break an example.  It must exit
with 0, or, where the block's next line shows ``so3-interp: error: ...``, with 2 and exactly that
line on stderr.  Fenced ``python`` blocks that need no ROS are run too.
"""

import os
from pathlib import Path
import re
import shlex
import subprocess
import sys
from typing import Iterator, List, NamedTuple, Tuple

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / 'README.md', *sorted((ROOT / 'doc').glob('*.md'))]
PROGRAM = 'so3-interp'
ERROR = 'so3-interp: error:'
#: Markdown links and images; the target ends at the first space or closing parenthesis.
LINK = re.compile(r'!?\[[^\]]*\]\(([^)\s]+)[^)]*\)')


class Example(NamedTuple):
    doc: Path
    line: int
    text: str  # the command, or the code of a python block
    error: str  # the stderr line the document shows, or '' if it shows none


def _blocks(text: str) -> Iterator[Tuple[str, int, List[str]]]:
    """Yield (language, first line number, lines) of each fenced or indented code block."""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        fence = re.match(r'\s*```\s*(\w*)', lines[i])
        if fence:
            end = next((j for j in range(i + 1, len(lines)) if lines[j].strip() == '```'),
                       len(lines))
            yield fence.group(1), i + 2, lines[i + 1:end]
            i = end + 1
        elif lines[i].startswith('    ') and (i == 0 or not lines[i - 1].strip()):
            end = i
            while end < len(lines) and (lines[end].startswith('    ') or not lines[end].strip()):
                end += 1
            yield '', i + 1, [line[4:] for line in lines[i:end]]
            i = end
        else:
            i += 1


def _commands(doc: Path) -> Iterator[Example]:
    for _, first, block in _blocks(doc.read_text()):
        i = 0
        while i < len(block):
            line = block[i].strip()
            start = i
            line = line[2:] if line.startswith('$ ') else line
            if '&& ' + PROGRAM + ' ' in line:
                line = line[line.index('&& ' + PROGRAM) + 3:]
            if not line.startswith(PROGRAM + ' '):
                i += 1
                continue
            while line.endswith('\\') and i + 1 < len(block):
                i += 1
                line = line[:-1] + ' ' + block[i].strip()
            i += 1
            shown = block[i].strip() if i < len(block) else ''
            yield Example(doc, first + start, line, shown if shown.startswith(ERROR) else '')


def _python_blocks(doc: Path) -> Iterator[Example]:
    for language, first, block in _blocks(doc.read_text()):
        code = '\n'.join(block)
        if language == 'python' and 'rclpy' not in code:
            yield Example(doc, first, code, '')


COMMANDS = [example for doc in DOCS for example in _commands(doc)]
PYTHON = [example for doc in DOCS for example in _python_blocks(doc)]


def _id(example: Example) -> str:
    return f'{example.doc.relative_to(ROOT)}:{example.line}'


def _run(argv: List[str], cwd: Path) -> subprocess.CompletedProcess:
    (cwd / 'doc').mkdir(exist_ok=True)
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND='Agg')
    return subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=300,
                          stdin=subprocess.DEVNULL)


def test_the_documents_show_commands_and_code():
    # The readers' examples are what these tests run: a parser that found none checks nothing.
    assert len(COMMANDS) >= 10 and len(PYTHON) >= 1
    readme = [example.text for example in COMMANDS if example.doc.name == 'README.md']
    assert ('so3-interp compare --sequence ZYZ --start 30 50 70 --goal 70 150 80 --degrees'
            in readme)


@pytest.mark.parametrize('example', COMMANDS, ids=_id)
def test_every_command_shown_runs_as_written(example, tmp_path):
    arguments = shlex.split(example.text)[1:]
    result = _run([sys.executable, '-m', 'so3_interp', *arguments], tmp_path)
    if example.error:
        assert result.returncode == 2, result.stdout + result.stderr
        assert ' '.join(result.stderr.split()) == ' '.join(example.error.split())
        assert result.stdout == ''
    else:
        assert result.returncode == 0, result.stderr


@pytest.mark.parametrize('example', PYTHON, ids=_id)
def test_every_python_block_without_ros_runs(example, tmp_path):
    result = _run([sys.executable, '-c', example.text], tmp_path)
    assert result.returncode == 0, result.stderr


def _slug(heading: str) -> str:
    """Return GitHub's anchor for a heading: lower case, punctuation dropped, spaces to '-'."""
    text = re.sub(r'[^\w\- ]', '', heading.strip().lower())
    return text.replace(' ', '-')


def _anchors(doc: Path) -> set:
    anchors, seen = set(), {}
    inside = False
    for line in doc.read_text().splitlines():
        if line.strip().startswith('```'):
            inside = not inside
        heading = re.match(r'#{1,6} (.*)', line)
        if heading and not inside:
            slug = _slug(heading.group(1))
            anchors.add(slug if slug not in seen else f'{slug}-{seen[slug]}')
            seen[slug] = seen.get(slug, 0) + 1
    return anchors


LINKS = [(doc, target) for doc in DOCS for target in dict.fromkeys(LINK.findall(doc.read_text()))
         if not re.match(r'[a-z]+:', target)]


def test_the_documents_link_each_other():
    assert LINKS
    linked = {(ROOT / target.partition('#')[0]).resolve()
              for doc, target in LINKS if doc.name == 'README.md'}
    missing = [page.name for page in DOCS[1:] if page.resolve() not in linked]
    assert not missing, f'doc pages the README does not link: {missing}'


@pytest.mark.parametrize('doc, target', LINKS, ids=[f'{d.name}->{t}' for d, t in LINKS])
def test_every_relative_link_resolves(doc, target):
    path, _, anchor = target.partition('#')
    destination = (doc.parent / path).resolve() if path else doc
    assert destination.exists(), f'{doc.name}: {target} does not exist'
    if anchor and destination.suffix == '.md':
        assert anchor in _anchors(destination), f'{doc.name}: no heading #{anchor}'
