"""The documentation site: every public name has its page, a broken gallery example fails the build, and the
results a notebook shows are tables."""

import importlib.util
import re
import warnings
from pathlib import Path

import pytest

from quartercar import Case, interior_noise
from quartercar.acoustics import EXAMPLE_NTF
from quartercar.errors import RoadModelWarning

ROOT = Path(__file__).parents[1]


def _api():
    spec = importlib.util.spec_from_file_location("quartercar_docs_api", ROOT / "docs" / "_api.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_public_name_is_on_its_package_page():
    """Every name of every public package's ``__all__`` is on that package's page: in its summary table (a page of
    its own) or, for a class documented by another package, as a link to it."""
    api = _api()
    import quartercar

    assert set(quartercar.__all__) - {"__version__"} == set(api.public_names("quartercar"))
    for package in api.PACKAGES:
        text = api.page(package)
        listed = re.findall(r"^   (\w+)$", text, re.M)
        linked = re.findall(rf"^\* ``{re.escape(package)}\.(\w+)``", text, re.M)
        assert sorted(listed + linked) == sorted(api.public_names(package)), package
        for name in linked:
            assert name in re.findall(r"^   (\w+)$", api.page(api.home(package, name)), re.M)


def _build(source: Path, out: Path, *options: str) -> int:
    pytest.importorskip("sphinx_gallery", reason='the site needs pip install ".[docs]"')
    from sphinx.cmd.build import build_main

    return build_main(["-b", "html", "-W", "-q", *options, str(source), str(out)])


def test_the_api_reference_has_a_page_per_public_name(tmp_path):
    """The site without its gallery (``plot_gallery = 0``; CI builds it whole): a generated page per name."""
    import shutil

    api = _api()
    skip = shutil.ignore_patterns("_build", "api", "gallery", "sg_execution_times.rst")
    shutil.copytree(ROOT / "docs", tmp_path / "docs", ignore=skip)  # a copy: the build writes its pages beside
    shutil.copytree(ROOT / "examples" / "gallery", tmp_path / "examples" / "gallery")
    assert _build(tmp_path / "docs", tmp_path / "html", "-D", "plot_gallery=0", "-d", str(tmp_path / "doctrees")) == 0
    generated = tmp_path / "html" / "api" / "generated"
    for package in api.PACKAGES:
        for name in api.public_names(package):
            if api.home(package, name) == package:
                assert (generated / f"{package}.{name}.html").is_file(), f"{package}.{name}"
    page = (generated / "quartercar.Case.html").read_text()
    for method in ("bands", "psd", "simulate", "with_value", "modal"):
        assert f'id="quartercar.Case.{method}"' in page


def test_a_broken_gallery_example_fails_the_build(tmp_path, capsys):
    examples = tmp_path / "examples"
    examples.mkdir()
    (examples / "README.txt").write_text("Gallery\n=======\n")
    (examples / "plot_broken.py").write_text('"""\nBroken\n======\n"""\nraise RuntimeError("this example is broken")\n')
    source = tmp_path / "docs"
    source.mkdir()
    (source / "index.rst").write_text("Site\n====\n\n.. toctree::\n\n   gallery/index\n")
    (source / "conf.py").write_text(
        "extensions = ['sphinx_gallery.gen_gallery']\n"
        f"sphinx_gallery_conf = {{'examples_dirs': {str(examples)!r}, 'gallery_dirs': 'gallery'}}\n"
    )
    assert _build(source, tmp_path / "html") != 0
    assert "this example is broken" in capsys.readouterr().err  # it failed for the example, not the set-up


def test_a_notebook_shows_cases_and_results_as_tables():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        case = Case("hfm-rb")
        shown = {
            "case": case._repr_html_(),
            "bands": case.bands()._repr_html_(),
            "modes": case.modal()._repr_html_(),
            "ear": interior_noise(case, ntf=EXAMPLE_NTF)._repr_html_(),
        }
    for name, text in shown.items():
        assert text.count("<table") == 1 and "</table>" in text, name
    assert "P-HFM-RB" in shown["case"] and "c-class" in shown["case"]
    assert "body_acc 50-500" in shown["bands"] and "m/s^2" in shown["bands"]
    assert "ring" in shown["modes"] and "LA_dBA" in shown["ear"]


def test_the_gallery_has_eight_to_sixteen_titled_examples():
    examples = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))
    assert 8 <= len(examples) <= 16
    for path in examples:
        title = path.read_text(encoding="utf-8").split('"""')[1].strip().splitlines()
        assert len(title) > 2 and set(title[1]) == {"="} and len(title[1]) >= len(title[0]), path.name
