"""Checks of the built book (book/_build/html), as a reader would meet it.

Run after the workflow has built the book (`snakemake --cores 2`, or with
`--configfile .test/config.yaml`); every test skips, with that reason, when
there is no built book. Screenshots of every page taken with headless
Chromium at 1280 px land in book/_build/screenshots/ for a person to look at;
the same load of the page measures every table and display equation against
the content column and the weight of glued numbers (one browser for all the
pages: tests/browser.py).
"""

from __future__ import annotations

import functools
import json
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
HTML = BOOK / "_build" / "html"
GENERATED = BOOK / "generated"

pytestmark = pytest.mark.skipif(
    not (HTML / "index.html").is_file(),
    reason="the book is not built: run `snakemake --cores 2` (or with --configfile .test/config.yaml) first",
)


def toc_files() -> list[str]:
    """Document names of the table of contents, in order."""
    toc = yaml.safe_load((BOOK / "_toc.yml").read_text(encoding="utf-8"))
    files = [toc["root"]]
    for part in toc.get("parts", []):
        files += [chapter["file"] for chapter in part["chapters"]]
    return files


def pages() -> list[Path]:
    return sorted(HTML.rglob("*.html"))


class _Collector(HTMLParser):
    """Images, figures and remote resources of one page."""

    def __init__(self):
        super().__init__()
        self.images: list[str] = []
        self.figures = 0
        self.figure_images: list[int] = []
        self._in_figure = 0
        self.remote: list[str] = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "figure":
            self._in_figure += 1
            self.figures += 1
            self.figure_images.append(0)
        if tag in ("img", "object", "embed"):
            src = attrs.get("src") or attrs.get("data") or ""
            self.images.append(src)
            if self._in_figure:
                self.figure_images[-1] += 1
        if tag == "script" and re.match(r"(https?:)?//", attrs.get("src") or ""):
            self.remote.append(attrs["src"])
        if tag == "link" and attrs.get("rel") == "stylesheet" and re.match(r"(https?:)?//", attrs.get("href") or ""):
            self.remote.append(attrs["href"])
        if tag == "img" and re.match(r"(https?:)?//", attrs.get("src") or ""):
            self.remote.append(attrs["src"])

    def handle_endtag(self, tag):
        if tag == "figure":
            self._in_figure -= 1


def parse(page: Path) -> _Collector:
    collector = _Collector()
    collector.feed(page.read_text(encoding="utf-8"))
    return collector


def test_every_chapter_of_the_toc_is_built():
    missing = [f for f in toc_files() if not (HTML / f"{f}.html").is_file()]
    assert not missing, f"chapters without a page: {missing}"


@pytest.mark.parametrize("name", [f for f in toc_files() if f.startswith("generated/")])
def test_figure_pages_have_their_images(name):
    page = HTML / f"{name}.html"
    found = parse(page)
    assert all(n > 0 for n in found.figure_images), f"{name}: a figure without an image"
    for src in found.images:
        assert not src.startswith("data:") or len(src) > 100, f"{name}: empty inline image"
        if src.startswith("data:"):
            continue
        target = (page.parent / src.split("#")[0]).resolve()
        assert target.is_file() and target.stat().st_size > 0, f"{name}: image {src} is missing"


def test_figure_chapters_show_figures():
    """The chapters that reproduce the paper's figures do contain figures."""
    for name in ("generated/methodology", "generated/cycle", "generated/road"):
        if name in toc_files():
            assert parse(HTML / f"{name}.html").figures > 0, name


@pytest.mark.parametrize("notebook", sorted(p.name for p in GENERATED.glob("*.ipynb")))
def test_no_executed_cell_shows_an_error(notebook):
    nb = json.loads((GENERATED / notebook).read_text(encoding="utf-8"))
    problems = []
    for i, cell in enumerate(nb["cells"]):
        for out in cell.get("outputs", []):
            if out["output_type"] == "error":
                problems.append(f"cell {i}: {out.get('ename')}: {out.get('evalue')}")
            elif out["output_type"] == "stream" and out.get("name") == "stderr":
                problems.append(f"cell {i} wrote to stderr: {''.join(out['text'])[:200]}")
    assert not problems, problems


def test_pages_show_no_traceback_or_stderr():
    for page in pages():
        text = page.read_text(encoding="utf-8")
        assert "Traceback (most recent call last)" not in text, page.name
        assert 'class="output stderr"' not in text, page.name
        assert 'class="output traceback"' not in text, page.name


ABSOLUTE = [
    re.escape(str(ROOT)),
    r"/root/",
    r"/home/[A-Za-z]",
    r"/tmp/",
    r"site-packages",
    r"file:///",
]


def test_no_absolute_path_of_the_build_machine():
    pattern = re.compile("|".join(ABSOLUTE))
    offenders = []
    for path in list(pages()) + sorted(HTML.glob("_sources/**/*")) + sorted(GENERATED.glob("*.ipynb")):
        if path.is_file() and path.suffix in (".html", ".ipynb", ".md", ".txt"):
            for match in pattern.finditer(path.read_text(encoding="utf-8", errors="replace")):
                offenders.append(f"{path.relative_to(ROOT)}: {match.group(0)}")
    assert not offenders, offenders[:10]


def test_mathematics_is_served_locally():
    local = HTML / "_static" / "mathjax" / "tex-chtml.js"
    assert local.is_file(), "the offline MathJax is not in _static"
    for page in pages():
        text = page.read_text(encoding="utf-8")
        assert not re.search(r"""src=["'](https?:)?//[^"']*mathjax""", text, re.I), page.name
        assert parse(page).remote == [], f"{page.name} loads remote resources: {parse(page).remote}"


def test_every_cross_reference_resolved():
    """No {numref}/{eq}/{doc} left unresolved (Sphinx would print the raw role)."""
    for page in pages():
        text = page.read_text(encoding="utf-8")
        assert not re.search(r"\{(numref|eq|doc|glue:text|cite)\}`", text), page.name


# -- as a reader sees it ----------------------------------------------------------------------

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
SHOTS = BOOK / "_build" / "screenshots"


@pytest.fixture(scope="module")
def rendered():
    """``render(name)``: the page at a 1280 x 2400 px window, as ``{"png": bytes, "probe": dict}``, once per page.

    One browser for the module (``tests/browser.py``), one load per page: the screenshot and the measurements
    of :data:`_PROBE`, taken after MathJax has typeset the page.
    """
    from browser import Browser

    browser = Browser(CHROMIUM)
    cache = {}

    def render(name: str) -> dict:
        if name not in cache:
            page = browser.open((HTML / f"{name}.html").as_uri(), 1280, 2400)
            try:
                cache[name] = {"probe": page.evaluate(_PROBE), "png": page.screenshot()}
            finally:
                page.close()
        return cache[name]

    yield render
    browser.close()


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium (Debian package chromium) is not installed")
@pytest.mark.parametrize("name", toc_files())
def test_screenshot_of_page(name, rendered):
    """A screenshot renders and is not blank; the PNGs are kept for a person to look at."""
    from matplotlib.image import imread

    if not (HTML / f"{name}.html").is_file():
        pytest.skip(f"{name} is not in this build")
    SHOTS.mkdir(parents=True, exist_ok=True)
    out = SHOTS / (name.replace("/", "_") + ".png")
    out.write_bytes(rendered(name)["png"])
    image = imread(out)
    assert image.shape[0] == 2400 and image.shape[1] == 1280
    assert image[..., :3].std() > 0.05, "the screenshot is (nearly) blank"


# -- the paper's figures and tables, and the book's own ------------------------------------------

PAPER_FIGURES = range(1, 24)
PAPER_TABLES = range(1, 7)
_COUNTERPART = re.compile(r"Counterpart of the paper\u2019?'?s (Figs?|Tables?)\.? ([0-9][0-9, and–-]*)")


def _numbers(text: str) -> set[int]:
    """'1 and 10' -> {1, 10}; '21–23' -> {21, 22, 23}; '4, 5, 6' -> {4, 5, 6}."""
    found = set()
    for a, b in re.findall(r"(\d+)(?:\s*[–-]\s*(\d+))?", text):
        found |= set(range(int(a), int(b or a) + 1))
    return found


class _Captions(HTMLParser):
    """Text of every figure caption and table caption of a page, and the images' alt texts."""

    def __init__(self):
        super().__init__()
        self.captions: list[str] = []
        self.alts: list[str] = []
        self._depth = 0
        self._text: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag in ("figcaption", "caption"):
            self._depth += 1
            self._text = []
        if tag == "img":
            self.alts.append(dict(attrs).get("alt") or "")

    def handle_endtag(self, tag):
        if tag in ("figcaption", "caption") and self._depth:
            self._depth -= 1
            self.captions.append(" ".join("".join(self._text).split()))

    def handle_data(self, data):
        if self._depth:
            self._text.append(data)


@functools.lru_cache(maxsize=None)
def captions(name: str) -> _Captions:
    parser = _Captions()
    parser.feed((HTML / f"{name}.html").read_text(encoding="utf-8"))
    return parser


def counterparts() -> dict[str, dict[int, list[str]]]:
    """Paper figure/table number -> the pages whose captions say they are its counterpart."""
    found = {"Fig": {}, "Table": {}}
    for name in toc_files():
        for caption in captions(name).captions:
            for kind, numbers in _COUNTERPART.findall(caption.replace("’", "'")):
                for n in _numbers(numbers):
                    found["Fig" if kind.startswith("Fig") else "Table"].setdefault(n, []).append(name)
    return found


def test_every_paper_figure_and_table_has_a_labelled_counterpart():
    """Every figure 1–23 and table 1–6 of the paper has a caption "Counterpart of the paper's Fig. N"."""
    found = counterparts()
    missing = [f"Fig. {n}" for n in PAPER_FIGURES if n not in found["Fig"]]
    missing += [f"Table {n}" for n in PAPER_TABLES if n not in found["Table"]]
    assert not missing, f"no caption says it is the counterpart of the paper's {', '.join(missing)}"


def test_no_caption_writes_a_paper_number_bare():
    """The paper's numbers are written as the paper's ('the paper's Fig. 17'), never as 'paper Figure 17'."""
    bare = re.compile(r"\(paper (Figure|Table)s? \d|\bpaper Figures? \d")
    offenders = [(name, c[:80]) for name in toc_files() for c in captions(name).captions if bare.search(c)]
    assert not offenders, offenders


def test_images_have_alt_text_saying_what_they_show():
    """Not a hashed file name: words, at least a short sentence."""
    offenders = []
    for name in toc_files():
        for alt in captions(name).alts:
            if not alt or re.fullmatch(r"[0-9a-f]{16,}(\.\w+)?", alt) or alt.endswith((".png", ".svg")) or len(alt.split()) < 4:
                offenders.append((name, alt[:60]))
    assert not offenders, offenders


#: The fewest figures each chapter shows (the counterparts of the paper's, and the book's own).
FIGURES_PER_CHAPTER = {
    "generated/methodology": 1,  # Figs. 1 and 10
    "generated/models": 6,  # Figs. 2-6 and the frequency responses
    "generated/cycle": 1,  # Fig. 7
    "generated/road": 3,  # Figs. 8, 9, 20
    "generated/doe": 3,  # Figs. 11, 13, 15
    "generated/sizing": 3,  # Figs. 12, 14, 16
    "generated/results": 7,  # Figs. 17-19, their spectra, Figs. 21-23
    "generated/comfort": 2,
}


@pytest.mark.parametrize("name", sorted(FIGURES_PER_CHAPTER))
def test_chapter_shows_its_figures(name):
    if name not in toc_files():
        pytest.skip(f"{name} is not in this book")
    found = parse(HTML / f"{name}.html").figures
    assert found >= FIGURES_PER_CHAPTER[name], f"{name}: {found} figures, expected at least {FIGURES_PER_CHAPTER[name]}"


# -- measured in the browser ------------------------------------------------------------------------

#: Tables' widths against their column, display equations' widths against their room, and glued numbers'
#: weights, measured once MathJax has typeset the page (and 300 ms later, for the layout to settle).
_PROBE = """(async function () {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) { await MathJax.startup.promise; }
  await new Promise(function (done) { setTimeout(done, 300); });
  var out = {tables: [], pasted: [], equations: []};
  document.querySelectorAll('article table').forEach(function (t) {
    var box = t.closest('.pst-scrollable-table-container') || t.parentElement;
    var label = t.id || (t.closest('[id]') || {}).id || '';
    out.tables.push({id: label, table: t.scrollWidth, column: box.clientWidth});
  });
  document.querySelectorAll('article div.math').forEach(function (box) {
    var math = box.querySelector('mjx-math');
    if (!math) { return; }
    var number = box.querySelector('.eqno');
    var room = box.clientWidth - (number ? number.offsetWidth : 0);
    out.equations.push({id: box.id || '', width: Math.ceil(math.getBoundingClientRect().width), room: room});
  });
  document.querySelectorAll('span.pasted-text').forEach(function (s) {
    if (!s.closest('strong, b, h1, h2, h3, h4, th, figcaption, caption')) {
      out.pasted.push({text: s.textContent.slice(0, 40), weight: getComputedStyle(s).fontWeight});
    }
  });
  return out;
})()"""


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium (Debian package chromium) is not installed")
@pytest.mark.parametrize("name", toc_files())
def test_the_browser_measures_every_table_and_display_equation(name, rendered):
    """The measurements below see what the page's HTML holds (a changed theme could leave them nothing to check)."""
    if not (HTML / f"{name}.html").is_file():
        pytest.skip(f"{name} is not in this build")
    html = (HTML / f"{name}.html").read_text(encoding="utf-8")
    article = html[html.index("<article"):html.index("</article>")]
    probe = rendered(name)["probe"]
    assert len(probe["tables"]) == article.count("<table")
    assert len(probe["equations"]) == len(re.findall(r'<div class="math[ "]', article))


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium (Debian package chromium) is not installed")
@pytest.mark.parametrize("name", toc_files())
def test_tables_fit_the_content_column(name, rendered):
    """No table is wider than its column at 1280 px (a wide table is clipped behind a scroll bar)."""
    if not (HTML / f"{name}.html").is_file():
        pytest.skip(f"{name} is not in this build")
    wide = [t for t in rendered(name)["probe"]["tables"] if t["table"] > t["column"] + 1]
    assert not wide, f"{name}: tables wider than the content column: {wide}"


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium (Debian package chromium) is not installed")
@pytest.mark.parametrize("name", toc_files())
def test_display_equations_fit_the_content_column(name, rendered):
    """A display equation wider than the column is cut off at its right edge: break it into lines."""
    if not (HTML / f"{name}.html").is_file():
        pytest.skip(f"{name} is not in this build")
    wide = [e for e in rendered(name)["probe"]["equations"] if e["width"] > e["room"] + 1]
    assert not wide, f"{name}: equations wider than the content column: {wide}"


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium (Debian package chromium) is not installed")
@pytest.mark.parametrize("name", [f for f in toc_files() if f.startswith("generated/")])
def test_glued_numbers_are_in_normal_weight(name, rendered):
    if not (HTML / f"{name}.html").is_file():
        pytest.skip(f"{name} is not in this build")
    bold = [p for p in rendered(name)["probe"]["pasted"] if int(p["weight"]) > 400]
    assert not bold, f"{name}: glued text in bold: {bold[:5]}"
