"""The layers, read from the imports: none upwards, no cycle, no modules at the top level."""

import ast
from pathlib import Path
from typing import Dict, Set

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / 'so3_interp'
#: Each layer may import its own and those with a lower rank; the adapters import neither other.
RANKS = {'rotations': 0, 'paths': 1, 'comparison': 2, 'trajectory': 3, 'planner': 4,
         'study': 4, 'cli': 5, 'ros': 5}
#: The package's face, which may import any layer but is imported by none.
FACE = {'__init__', '__main__'}


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix('').parts
    return '.'.join(parts[:-1] if parts[-1] == '__init__' else parts)


def _imports() -> Dict[str, Set[str]]:
    """Map each module of the package to the package's modules it imports (resolved)."""
    graph = {}
    for path in sorted(PACKAGE.rglob('*.py')):
        name = _module_name(path)
        package = name if path.name == '__init__.py' else name.rpartition('.')[0]
        found = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom):
                base = package.split('.')
                if node.level:
                    base = base[:len(base) - node.level + 1]
                    target = '.'.join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ''
                if target.split('.')[0] != 'so3_interp':
                    continue
                # `from . import formats` names modules; `from .x import name` names objects.
                for alias in node.names:
                    candidate = f'{target}.{alias.name}'
                    found.add(candidate if _exists(candidate) else target)
            elif isinstance(node, ast.Import):
                found.update(a.name for a in node.names if a.name.split('.')[0] == 'so3_interp')
        graph[name] = found - {name}
    return graph


def _exists(module: str) -> bool:
    path = PACKAGE.parent.joinpath(*module.split('.'))
    return path.with_suffix('.py').is_file() or (path / '__init__.py').is_file()


def _layer(module: str) -> str:
    parts = module.split('.')
    return parts[1] if len(parts) > 1 else '__init__'


GRAPH = _imports()


def test_the_top_level_holds_only_the_face_the_orchestrators_and_the_layers():
    modules = {p.stem for p in PACKAGE.glob('*.py')}
    folders = {p.name for p in PACKAGE.iterdir() if (p / '__init__.py').is_file()}
    assert modules == FACE | {'planner', 'study'}
    assert folders == {'rotations', 'paths', 'comparison', 'trajectory', 'cli', 'ros'}


def test_every_subpackage_says_what_it_offers():
    for init in PACKAGE.glob('*/__init__.py'):
        docstring = ast.get_docstring(ast.parse(init.read_text()))
        assert docstring and len(docstring.splitlines()) >= 3, init


@pytest.mark.parametrize('module', sorted(m for m in GRAPH if _layer(m) not in FACE))
def test_no_module_imports_a_higher_layer_or_the_face(module):
    rank = RANKS[_layer(module)]
    for imported in GRAPH[module]:
        layer = _layer(imported)
        assert layer not in FACE, f'{module} imports the package face {imported}'
        assert RANKS[layer] < rank or layer == _layer(module), \
            f'{module} (layer {_layer(module)}) imports {imported} (layer {layer})'


def test_nothing_imports_the_adapters_but_the_face():
    for module, imported in GRAPH.items():
        for target in imported:
            if _layer(target) in ('cli', 'ros') and _layer(module) != _layer(target):
                assert module == 'so3_interp.__main__' and target == 'so3_interp.cli.main', \
                    f'{module} imports the adapter {target}'


def test_the_import_graph_has_no_cycle():
    done, active = set(), []

    def visit(module):
        if module in active:
            pytest.fail('import cycle: ' + ' -> '.join(active[active.index(module):] + [module]))
        if module in done:
            return
        active.append(module)
        for target in GRAPH.get(module, ()):
            visit(target)
        active.pop()
        done.add(module)

    for module in GRAPH:
        visit(module)


def test_the_graph_is_read_from_real_imports():
    # The reader must see what the code imports, or the tests above check nothing.
    assert 'so3_interp.comparison.candidates' in GRAPH['so3_interp.trajectory.rates']
    assert 'so3_interp.cli.formats' in GRAPH['so3_interp.cli.main']
    assert 'so3_interp.study' in GRAPH['so3_interp.cli.main']
    assert 'so3_interp.rotations.euler' in GRAPH['so3_interp.rotations']
