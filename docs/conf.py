# Sphinx configuration of the reference site (`cmake --build build --target docs` ->
# build/docs/html/index.html; docs/CMakeLists.txt): the pages of docs/ (Markdown, read by MyST),
# the C++ API from Doxygen's XML (Breathe) and the Python API from the built module's docstrings
# (autodoc, numpy-style sections read by napoleon). Built with warnings as errors (-W).
# Debian packages: python3-sphinx, python3-breathe, python3-myst-parser, furo, doxygen.
import os

project = "stickslip"
author = "the stickslip developers"
version = release = os.environ.get("STICKSLIP_VERSION", "")
extensions = ["myst_parser", "breathe", "sphinx.ext.autodoc", "sphinx.ext.mathjax"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["api/Doxyfile.in", "CMakeLists.txt"]
breathe_projects = {"stickslip": os.environ.get("STICKSLIP_DOXYGEN_XML", "")}
breathe_default_project = "stickslip"
breathe_default_members = ("members",)
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # pybind11's signatures are in the docstrings' first lines
myst_heading_anchors = 3
html_theme = "furo"
html_title = "stickslip " + release
# The pages link to source files of the repository (`../src/...`, `configs/...`); those are not
# documents of the site.
suppress_warnings = ["myst.xref_missing"]


# numpy-style sections (Parameters, Raises) of the functions' docstrings, read by napoleon's
# parser. Not through the napoleon extension itself: it would also read a property's docstring
# "the equilibrium, shape (n,), in the model's states (belt: x_e [m], ...)" as "type: text".
def _numpy_sections(app, what, name, obj, options, lines):
    if what not in ("function", "method"):
        return
    from sphinx.ext.napoleon import Config
    from sphinx.ext.napoleon.docstring import NumpyDocstring
    lines[:] = NumpyDocstring(lines, Config(napoleon_use_param=True, napoleon_use_rtype=True), app, what,
                              name, obj, options).lines()


def setup(app):
    app.connect("autodoc-process-docstring", _numpy_sections)
