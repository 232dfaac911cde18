"""The outputs' text (CSV, markdown tables) and their writing, each file atomically."""
import csv
import io
import os
import tempfile

import numpy as np


def umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path, data):
    """Write to a temporary name in path's folder, then rename over path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, 0o666 & ~umask())  # mkstemp's 0600 would survive the rename
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def cell(value):
    """A CSV cell: floats at full precision, so the CSV is the data as plotted."""
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return value


def csv_text(header, rows):
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([cell(v) for v in row] for row in rows)
    return out.getvalue()


MAX_CELL = 300  # characters of a table cell; longer text goes to the appendix


def md_cell(value):
    text = str(value).replace("\n", " ")
    if len(text) > MAX_CELL:
        text = text[:MAX_CELL - 1] + "…"
    return text.replace("|", "\\|")


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(md_cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)
