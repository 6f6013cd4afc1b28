"""The explorer page: one self-contained HTML file (plotly.js, the panels and their data inlined).

The file makes no request: plotly.js (the copy shipped with the ``plotly`` package) and the data
are embedded gzip-compressed and base64-encoded, and the page inflates them with the browser's
own ``DecompressionStream``. Everything the page draws is in :mod:`.panels`; the drawing code is
``static/explorer.js`` (maps, diagrams, runs, indices) and ``static/explorer_kinds.js`` (torque and
drag, log analyses, the bit–rock and wave runs' figures).
"""

from __future__ import annotations

import functools
import html
import json
from importlib import resources

from .blob import Blob
from .panels import panel
from .units import DEFAULT_SYSTEM, SYSTEMS

__all__ = ["page_html", "plotly_js_gz"]

#: the page's drawing code, in this order (one script)
_SCRIPTS = ("explorer.js", "explorer_kinds.js")

_CSS = """
body { font: 14px/1.35 system-ui, sans-serif; margin: 0; color: #222; }
header { display: flex; gap: 1.2em; align-items: center; padding: 8px 14px; background: #f3f3f3; border-bottom: 1px solid #ddd; }
header h1 { font-size: 16px; margin: 0; }
#message { padding: 4px 14px; min-height: 1.3em; color: #555; }
#message.error { color: #b00020; font-weight: 600; }
#live-form { padding: 4px 14px; display: flex; gap: 1em; flex-wrap: wrap; align-items: center; }
#panels { display: grid; grid-template-columns: repeat(var(--columns, 1), minmax(0, 1fr)); gap: 8px; padding: 8px; }
.panel { border: 1px solid #ddd; border-radius: 4px; padding: 4px; min-width: 0; }
.controls { display: flex; gap: 0.8em; align-items: center; font-size: 12px; padding: 2px 4px; flex-wrap: wrap; }
.hint { color: #777; }
.run { display: grid; grid-template-columns: minmax(0, 3fr) minmax(0, 2fr); }
.run-title, .run .depth, .run .wide { grid-column: 1 / -1; font-size: 13px; padding: 6px 8px 0; }
"""


@functools.lru_cache(maxsize=1)
def plotly_js_gz() -> str:
    """plotly.js of the installed ``plotly`` package, gzip-compressed and base64-encoded."""
    import base64
    import gzip

    from plotly.offline import get_plotlyjs

    return base64.b64encode(gzip.compress(get_plotlyjs().encode("utf-8"), compresslevel=9, mtime=0)).decode("ascii")


def _script(kind: str, ident: str, text: str) -> str:
    return f'<script type="{kind}" id="{ident}">{text}</script>'


def page_html(datasets, names, *, overlays=(), live=None, title="stickslip explorer", columns=None) -> str:
    """The page of ``datasets`` (result datasets, named by ``names``) as one HTML string.

    ``overlays``: window-curve datasets drawn over the maps; ``live``: the live-mode settings
    (``{"form": [{"key", "value"}, ...]}``) or None for a static page; ``columns``: panels per row
    (default: all side by side, at most 3)."""
    blob = Blob()
    panels = [panel(ds, name, blob, overlays) for ds, name in zip(datasets, names)]
    data = {"panels": panels, "systems": SYSTEMS, "default_units": DEFAULT_SYSTEM, "live": live,
            "columns": columns or min(3, max(1, len(panels)))}
    text = json.dumps(data, allow_nan=False, separators=(",", ":")).replace("</", "<\\/")
    static = resources.files(__package__).joinpath("static")
    js = "\n".join([*(static.joinpath(f).read_text(encoding="utf-8") for f in _SCRIPTS),
                    'main().catch((e) => { message(`explorer failed to start: ${e}`, true); throw e; });'])
    form = '<form id="live-form" style="display:none"></form>'
    return "\n".join([
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>", f"<style>{_CSS}</style></head><body>",
        f"<header><h1>{html.escape(title)}</h1><label>units <select id=\"units\"></select></label></header>",
        '<div id="message"></div>', form, '<main id="panels"></main>',
        _script("application/octet-stream", "plotly-gz", plotly_js_gz()),
        _script("application/json", "explorer-data", text),
        _script("application/octet-stream", "explorer-blob", blob.encode()),
        f"<script>{js}</script>", "</body></html>", ""])
