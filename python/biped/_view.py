"""biped.Result.view(): the page of `biped view`, shown inline in Jupyter."""
import html as _html
import os
import tempfile

from . import _biped


class View:
    """The page `biped view` makes of a folder.

    html: the page (self-contained: data, uPlot and its script inlined).
    path: the folder it shows, where it is also written as view.html (open that
    file in a browser to follow its links to the CSVs).
    In Jupyter it shows inline, as an <iframe> of the page.
    """

    def __init__(self, folder, height=900):
        self.path = os.fspath(folder)
        self.height = int(height)
        self.html = _biped._view_html(self.path)
        with open(os.path.join(self.path, "view.html"), "w", encoding="utf-8") as f:
            f.write(self.html)

    def _repr_html_(self):
        # srcdoc holds the page as an attribute value: every quote and markup character escaped.
        return (f'<iframe srcdoc="{_html.escape(self.html, quote=True)}" '
                f'style="width: 100%; height: {self.height}px; border: 0" '
                'sandbox="allow-scripts" title="biped view"></iframe>')

    def __repr__(self):
        return f"<biped.View of {self.path}: {len(self.html) / 1e6:.2f} MB>"


def view(write, folder=None, height=900):
    """Writes a result into folder (a fresh temporary one by default) and returns its View."""
    if folder is None:
        folder = tempfile.mkdtemp(prefix="biped-view-")
    write(os.fspath(folder))
    return View(folder, height)
