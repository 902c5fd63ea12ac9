"""biped.Result: what biped.run returns."""
import csv
import io
import os

import numpy as np


def column(name, values):
    """One CSV column's texts as a numpy array: int64 for index and step, float when
    every text is a number (exactly as written), else the texts (dtype object)."""
    try:
        if name in ("index", "step"):
            return np.array([int(v) for v in values], dtype=np.int64)
        return np.array([float(v) for v in values], dtype=float)
    except ValueError:
        return np.array(values, dtype=object)


def frame(cols):
    """{name: array} as a pandas.DataFrame when pandas is installed, else the dict itself."""
    try:
        import pandas as pd
    except ImportError:
        return cols
    return pd.DataFrame(cols)


def table(text):
    """A CSV text (steps.csv, samples.csv) as columns: a pandas.DataFrame when
    pandas is installed, else a dict of numpy arrays (numbers exactly as written)."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    return frame({name: column(name, [r[j] for r in body]) for j, name in enumerate(header)})


class Result:
    """The result of biped.run.

    controllers: {name: ControllerResult}, in the order they ran.
    summary: summary.json as ``biped run`` writes it (single step; None for a walk).
    walking: True for a walking scenario.
    """

    def __init__(self, raw):
        self.name = raw["name"]
        self.walking = raw["walking"]
        self.controllers = dict(raw["controllers"])
        self.summary = raw.get("summary")
        self.wall_time_s = raw.get("wall_time_s")
        self._write = raw.get("write")

    def save(self, folder):
        """Writes the files ``biped run`` (single step) or ``biped walk --out`` (walking)
        writes: the CSVs, summary.json, scenario.resolved.yaml. Returns the folder."""
        self._write(os.fspath(folder))
        return folder

    def view(self, folder=None, height=900):
        """The page of ``biped view`` for this result (a biped.View): shown inline in
        Jupyter (an <iframe>); its files and view.html are written into ``folder``
        (default: a new temporary folder), which ``View.path`` names."""
        from ._view import view
        return view(self._write, folder, height)

    def __repr__(self):
        return f"<biped.Result {self.name}: {', '.join(self.controllers)}>"
