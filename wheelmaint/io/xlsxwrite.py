"""Excel workbooks of tables: one sheet per table, the values of the CSVs, reproducible bytes.

Each sheet has its header row frozen and an auto-filter over the table; numbers are rounded exactly
as in the CSVs (:func:`~wheelmaint.io.tables.round_for_output`, then the CSVs' 8 significant digits
for columns no unit rule names); dates are real Excel dates (``yyyy-mm-dd``), missing values empty
cells. Text is always stored as text (inline strings), never as a formula, so cells a spreadsheet
would execute need no quote character here (the CSVs add one). Cells of chosen columns are filled by
their value (e.g. risk "high" red).

The workbook's parts are written here as SpreadsheetML (ECMA-376), column by column with numpy: each
distinct value of a column is formatted and escaped once, every cell of the column is then an index
into those fragments, and the rows are joined from them in blocks of rows (so memory does not grow
with the whole sheet's text). The markup is the one xlsxwriter writes in its constant-memory mode
(inline strings, the same styles, widths, panes, filters and document properties; no theme part), at a small part of
its cost per cell: the choice and its measurement are in docs/decisions.md. Styles are made once per
column kind and colour (a handful per workbook), never per cell.

The same tables give the same bytes: the workbook's created and modified dates are the ``stamp``
passed in, and every member of the zip archive carries the fixed time stamp 1980-01-01.
"""

from __future__ import annotations

import datetime as dt
import math
import re
import struct
import zlib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from isal import isal_zlib

from .tables import FLOAT_FORMAT, round_for_output

__all__ = ["workbook_bytes", "Fill", "excel_columns"]

#: Fill colour of a cell [RGB hex] from its text value (None: no fill).
Fill = Callable[[str], str | None]
_WIDTH_SAMPLE = 200  # rows read to size a column
_MAX_WIDTH = 60  # characters
_DATE_FORMAT = "yyyy-mm-dd"
_EPOCH = np.datetime64("1899-12-30", "D")  # Excel's serial day 0 (1900 date system, after 1900-03-01)


#: Rows joined and compressed at a time: bounds the text held in memory (a few MB per block).
_BLOCK_ROWS = 5_000
#: ISA-L's deflate level of the archive's members (0-3): 1, as small as zlib's level 1 at about a sixth
#: of its CPU (docs/decisions.md); SpreadsheetML is repetitive enough that more buys little.
_DEFLATE_LEVEL = 1
_MAIN_NS = "http://schemas.openxmlformats.org/spreadsheetml/2006/main"
_REL_NS = "http://schemas.openxmlformats.org/officeDocument/2006/relationships"
_PKG_REL_NS = "http://schemas.openxmlformats.org/package/2006/relationships"
_XML_HEAD = '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f]")
_ESCAPED_CONTROL = re.compile(r"(_x[0-9a-fA-F]{4}_)")
# style indices (cellXfs) of the workbook: 0 default, 1 bold header, 2 date, 3.. one fill per colour
_BOLD, _DATE = 1, 2


@dataclass
class _Column:
    """One typed column: kind ("number", "date", "bool", "text"), values and where they are missing."""

    kind: str
    values: np.ndarray
    missing: np.ndarray


def _significant8(values: np.ndarray) -> np.ndarray:
    """``values`` as the CSVs print them (``%.8g``), back as floats; each distinct value formatted once."""
    if not values.size:
        return values.astype(float)
    distinct, inverse = np.unique(values, return_inverse=True)
    printed = np.array([float(FLOAT_FORMAT % v) for v in distinct.tolist()]) + 0.0
    return printed[inverse.reshape(values.shape)]


def _typed_columns(frame: pd.DataFrame) -> list[_Column]:
    """The cells of ``frame`` column by column, rounded like the CSVs (:func:`excel_columns`)."""
    rounded = round_for_output(frame)
    out: list[_Column] = []
    for name in rounded.columns:
        series = rounded[name]
        if pd.api.types.is_datetime64_any_dtype(series):
            days = series.to_numpy(dtype="datetime64[D]")
            missing = np.isnat(days)
            serial = np.where(missing, 0, (days - _EPOCH).astype(np.int64))
            out.append(_Column("date", serial, missing))
        elif pd.api.types.is_bool_dtype(series):
            values = series.to_numpy(dtype=bool)
            out.append(_Column("bool", values, np.zeros(len(values), dtype=bool)))
        elif pd.api.types.is_integer_dtype(series):
            values = series.to_numpy(dtype=np.int64)
            out.append(_Column("number", values, np.zeros(len(values), dtype=bool)))
        elif pd.api.types.is_float_dtype(series):
            values = series.to_numpy(dtype=float)
            finite = np.isfinite(values)
            printed = np.zeros(len(values))
            printed[finite] = _significant8(values[finite])
            out.append(_Column("number", printed, ~finite))
        else:
            objects = series.to_numpy(dtype=object)
            if pd.api.types.infer_dtype(objects, skipna=True) in ("string", "empty"):  # text and None/NaN only
                missing = pd.isna(objects)
                text = objects.copy()
            else:
                missing = np.fromiter((_missing(v) for v in objects), dtype=bool, count=len(objects))
                text = np.array([v if isinstance(v, str) else str(_plain(v)) for v in objects], dtype=object)
            text[missing] = ""
            out.append(_Column("text", text, missing))
    return out


def excel_columns(frame: pd.DataFrame) -> list[tuple[str, list[Any]]]:
    """The cells of ``frame`` column by column as (kind, values): kind "number" (float, None where not
    finite), "date" (Excel serial day numbers, None for NaT), "bool" or "text" (None where missing).

    Numbers are rounded like the CSVs (:func:`~wheelmaint.io.tables.round_for_output`, then 8
    significant digits).
    """
    out: list[tuple[str, list[Any]]] = []
    for column in _typed_columns(frame):
        values = column.values.tolist()
        if column.kind == "date":
            values = [float(v) for v in values]
        out.append((column.kind, [None if m else v for v, m in zip(values, column.missing.tolist(), strict=True)]))
    return out


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, pd.Timestamp):
        return value.date().isoformat()
    return value


def _missing(value) -> bool:
    return value is None or value is pd.NaT or (isinstance(value, float) and not math.isfinite(value))


def _width(name: str, texts: list[str]) -> float:
    """Column width [characters] from its header and first values (as xlsxwriter stores an integer width)."""
    chars = min(max(len(t) for t in [name, *texts]) + 2, _MAX_WIDTH)
    pixels = int(chars * 7 + 0.5) + 5  # Calibri 11: 7 px per digit, 5 px padding
    return (pixels * 256 // 7) / 256.0


def _column_letters(j: int) -> str:
    """Excel's name of the 0-based column ``j`` (0 -> A, 26 -> AA)."""
    letters = ""
    j += 1
    while j:
        j, rest = divmod(j - 1, 26)
        letters = chr(65 + rest) + letters
    return letters


def _escape(text: str) -> str:
    """Text for an inline string's <t> element: control characters as _xHHHH_ (and a literal _xHHHH_
    kept literal), then &, < and > escaped; as xlsxwriter writes them."""
    if "_x" in text:
        text = _ESCAPED_CONTROL.sub(r"_x005F\1", text)
    if not text.isprintable() and _CONTROL.search(text):  # printable text has no control character
        text = _CONTROL.sub(lambda m: f"_x{ord(m.group(0)):04X}_", text)
    if "&" in text or "<" in text or ">" in text:
        text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return text


def _attribute(text: str) -> str:
    return text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")


def _inline(text: str, style: int) -> str:
    """The tail of an inline-string cell (after its reference's row number) holding ``text``."""
    s = f' s="{style}"' if style else ""
    space = ' xml:space="preserve"' if text[:1].isspace() or text[-1:].isspace() else ""
    return f'"{s} t="inlineStr"><is><t{space}>{_escape(text)}</t></is></c>'


def _cell_tails(column: _Column, fill: Fill | None, styles: dict[str, int]) -> np.ndarray:
    """Every cell of ``column`` after its reference's row number (``'" t="b"><v>1</v></c>'`` ...), "" where missing:
    each distinct value made once, the cells indices into them."""
    values = column.values
    if column.kind == "text":
        codes, distinct = pd.factorize(values)
        pieces = _inline_tails(distinct.tolist(), fill, styles)
    else:
        distinct, codes = np.unique(values, return_inverse=True)
        codes = codes.reshape(values.shape)
        if column.kind == "bool":
            pieces = [f'" t="b"><v>{int(v)}</v></c>' for v in distinct.tolist()]
        elif column.kind == "date":
            pieces = [f'" s="{_DATE}"><v>{v}</v></c>' for v in distinct.tolist()]
        else:  # the shortest text that reads back as the same double; a whole number without ".0"
            pieces = [f'"><v>{text}</v></c>' for text in _number_texts(distinct)]
    table = np.array(pieces + [""], dtype=object)
    return table[np.where(column.missing, len(pieces), codes)]


def _inline_tails(texts: list[str], fill: Fill | None, styles: dict[str, int]) -> list[str]:
    """:func:`_inline` of each of a column's distinct ``texts``. Scans of the joined column tell whether
    any text needs escaping beyond &, < and >; where none does, nor a space at either end of a text
    (the usual case: ids, risks, reasons), the tails are made without a call per text."""
    joined = "|".join(texts)  # printable, and makes no "_x", "&", "<" or ">" between two texts
    if (
        fill is not None
        or "_x" in joined
        or (not joined.isprintable() and _CONTROL.search(joined))  # printable text has no control character
        or any([t[:1].isspace() or t[-1:].isspace() for t in texts])
    ):
        return [_inline(t, _fill_style(fill, t, styles)) for t in texts]  # a coloured column: a few values
    if "&" in joined or "<" in joined or ">" in joined:
        texts = [t.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;") for t in texts]
    cells = '" t="inlineStr"><is><t>' + np.array(texts, dtype=object) + "</t></is></c>"
    return cells.tolist()


def _number_texts(values: np.ndarray) -> list[str]:
    """The shortest text that reads back as each double (``repr``), a whole number without ".0" (as
    :func:`_number_text`); integers as they are."""
    if values.dtype.kind in "iu":
        return values.astype(str).tolist()
    values = values.astype(float)
    whole = np.isfinite(values) & (np.abs(values) < 1e16)
    whole[whole] = values[whole] == np.trunc(values[whole])
    out = np.empty(len(values), dtype=object)
    out[whole] = values[whole].astype(np.int64).astype(str).astype(object)
    out[~whole] = list(map(repr, values[~whole].tolist()))
    return out.tolist()


def _number_text(value: float) -> str:
    text = repr(value)
    return text[:-2] if text.endswith(".0") else text


def _fill_style(fill: Fill | None, text: str, styles: dict[str, int]) -> int:
    colour = fill(text) if fill is not None else None
    if not colour:
        return 0
    return styles.setdefault(colour.upper(), 3 + len(styles))


def _sheet_parts(title: str, frame: pd.DataFrame, fills: Mapping[str, Fill], styles: dict[str, int], selected: bool):
    """The worksheet's XML as a sequence of text pieces (the rows in blocks)."""
    names = [str(c) for c in frame.columns]
    columns = _typed_columns(frame)
    n_rows, n_cols = len(frame), len(names)
    letters = [_column_letters(j) for j in range(n_cols)]
    last = f"{letters[-1]}{n_rows + 1}" if n_cols else "A1"
    widths = []
    for j, (name, column) in enumerate(zip(names, columns, strict=True)):
        head = column.values[:_WIDTH_SAMPLE][~column.missing[:_WIDTH_SAMPLE]]
        if column.kind == "date":
            texts = [_DATE_FORMAT] if head.size else []
        elif column.kind == "bool":
            texts = [str(bool(v)) for v in head.tolist()]
        else:
            texts = [str(v) for v in head.tolist()]
        widths.append(f'<col min="{j + 1}" max="{j + 1}" width="{_width(name, texts):.16g}" customWidth="1"/>')
    tab = ' tabSelected="1"' if selected else ""
    yield (
        f'{_XML_HEAD}<worksheet xmlns="{_MAIN_NS}" xmlns:r="{_REL_NS}"><dimension ref="A1:{last}"/>'
        f'<sheetViews><sheetView{tab} workbookViewId="0"><pane ySplit="1" topLeftCell="A2" activePane="bottomLeft" '
        'state="frozen"/><selection pane="bottomLeft"/></sheetView></sheetViews><sheetFormatPr defaultRowHeight="15"/>'
        + (f"<cols>{''.join(widths)}</cols>" if widths else "")
        + "<sheetData>"
    )
    if n_cols:
        header = "".join(f'<c r="{c}1{_inline(name, _BOLD)}' for c, name in zip(letters, names, strict=True))
        yield f'<row r="1" spans="1:{n_cols}">{header}</row>'
    tails = [_cell_tails(column, fills.get(name), styles) for name, column in zip(names, columns, strict=True)]
    empty = [t == "" for t in tails]
    for start in range(0, n_rows, _BLOCK_ROWS):
        stop = min(start + _BLOCK_ROWS, n_rows)
        rows = np.arange(start + 2, stop + 2).astype(str).astype(object)
        # each cell is three pieces joined with the rest: '<c r="B', its row number, its tail; no cell
        # string is made on its own (a missing cell: three empty pieces)
        block = np.empty((stop - start, 3 * n_cols + 4), dtype=object)
        block[:, 0] = '<row r="'
        block[:, 1] = rows
        block[:, 2] = f'" spans="1:{n_cols}">'
        for j, (letter, tail, skip) in enumerate(zip(letters, tails, empty, strict=True)):
            cell = block[:, 3 * j + 3 : 3 * j + 6]
            cell[:, 0] = f'<c r="{letter}'
            cell[:, 1] = rows
            cell[:, 2] = tail[start:stop]
            missing = skip[start:stop]
            if missing.any():
                cell[missing, :2] = ""
        block[:, -1] = "</row>"
        yield "".join(block.ravel().tolist())
    yield "</sheetData>" + (f'<autoFilter ref="A1:{last}"/>' if n_cols else "")
    yield '<pageMargins left="0.7" right="0.7" top="0.75" bottom="0.75" header="0.3" footer="0.3"/></worksheet>'


def _styles_xml(styles: dict[str, int]) -> str:
    font = '<sz val="11"/><name val="Calibri"/><family val="2"/>'  # no theme part: no theme colour or scheme
    fills = "".join(
        f'<fill><patternFill patternType="solid"><fgColor rgb="FF{c}"/><bgColor indexed="64"/></patternFill></fill>'
        for c in styles
    )
    xfs = "".join(
        f'<xf numFmtId="0" fontId="0" fillId="{2 + k}" borderId="0" xfId="0" applyFill="1"/>'
        for k in range(len(styles))
    )
    return (
        f'{_XML_HEAD}<styleSheet xmlns="{_MAIN_NS}"><numFmts count="1"><numFmt numFmtId="164" formatCode="'
        f'{_DATE_FORMAT}"/></numFmts><fonts count="2"><font>{font}</font><font><b/>{font}</font></fonts>'
        f'<fills count="{2 + len(styles)}"><fill><patternFill patternType="none"/></fill><fill><patternFill '
        f'patternType="gray125"/></fill>{fills}</fills><borders count="1"><border><left/><right/><top/><bottom/>'
        '<diagonal/></border></borders><cellStyleXfs count="1"><xf numFmtId="0" fontId="0" fillId="0" borderId="0"/>'
        f'</cellStyleXfs><cellXfs count="{3 + len(styles)}"><xf numFmtId="0" fontId="0" fillId="0" borderId="0" '
        'xfId="0"/><xf numFmtId="0" fontId="1" fillId="0" borderId="0" xfId="0" applyFont="1"/><xf numFmtId="164" '
        f'fontId="0" fillId="0" borderId="0" xfId="0" applyNumberFormat="1"/>{xfs}</cellXfs><cellStyles count="1">'
        '<cellStyle name="Normal" xfId="0" builtinId="0"/></cellStyles><dxfs count="0"/><tableStyles count="0" '
        'defaultTableStyle="TableStyleMedium9" defaultPivotStyle="PivotStyleLight16"/></styleSheet>'
    )


def _quoted_sheet(name: str) -> str:
    """A sheet name as a formula refers to it (quoted unless plain)."""
    return name if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.]*", name) else "'" + name.replace("'", "''") + "'"


def _workbook_xml(sheets: Mapping[str, pd.DataFrame]) -> str:
    entries = "".join(
        f'<sheet name="{_attribute(name)}" sheetId="{k + 1}" r:id="rId{k + 1}"/>' for k, name in enumerate(sheets)
    )
    filters = []
    for k, (name, frame) in sorted(enumerate(sheets.items()), key=lambda item: item[1][0]):
        if len(frame.columns):
            ref = f"$A$1:${_column_letters(len(frame.columns) - 1)}${len(frame) + 1}"
            filters.append(
                f'<definedName name="_xlnm._FilterDatabase" localSheetId="{k}" hidden="1">'
                f"{_escape(_quoted_sheet(name))}!{ref}</definedName>"
            )
    names = f"<definedNames>{''.join(filters)}</definedNames>" if filters else ""
    return (
        f'{_XML_HEAD}<workbook xmlns="{_MAIN_NS}" xmlns:r="{_REL_NS}"><workbookPr/><bookViews><workbookView '
        f'xWindow="240" yWindow="15" windowWidth="16095" windowHeight="9660"/></bookViews><sheets>{entries}</sheets>'
        f'{names}<calcPr calcId="124519" fullCalcOnLoad="1"/></workbook>'
    )


def _package_parts(sheets: Mapping[str, pd.DataFrame], stamp: dt.datetime, title: str, creator: str) -> dict:
    n = len(sheets)
    kind = "application/vnd.openxmlformats-officedocument"
    overrides = [
        ("/docProps/app.xml", f"{kind}.extended-properties+xml"),
        ("/docProps/core.xml", "application/vnd.openxmlformats-package.core-properties+xml"),
        ("/xl/styles.xml", f"{kind}.spreadsheetml.styles+xml"),
        ("/xl/workbook.xml", f"{kind}.spreadsheetml.sheet.main+xml"),
    ] + [(f"/xl/worksheets/sheet{k + 1}.xml", f"{kind}.spreadsheetml.worksheet+xml") for k in range(n)]
    types = (
        f'{_XML_HEAD}<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types"><Default '
        'Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/><Default '
        'Extension="xml" ContentType="application/xml"/>'
        + "".join(f'<Override PartName="{p}" ContentType="{t}"/>' for p, t in overrides)
        + "</Types>"
    )
    office = "http://schemas.openxmlformats.org/officeDocument/2006/relationships"
    root_rels = (
        f'{_XML_HEAD}<Relationships xmlns="{_PKG_REL_NS}"><Relationship Id="rId1" Type="{office}/officeDocument" '
        f'Target="xl/workbook.xml"/><Relationship Id="rId2" Type="{_PKG_REL_NS}/metadata/core-properties" '
        f'Target="docProps/core.xml"/><Relationship Id="rId3" Type="{office}/extended-properties" '
        'Target="docProps/app.xml"/></Relationships>'
    )
    book_rels = (
        f'{_XML_HEAD}<Relationships xmlns="{_PKG_REL_NS}">'
        + "".join(
            f'<Relationship Id="rId{k + 1}" Type="{office}/worksheet" Target="worksheets/sheet{k + 1}.xml"/>'
            for k in range(n)
        )
        + f'<Relationship Id="rId{n + 1}" Type="{office}/styles" Target="styles.xml"/></Relationships>'
    )
    when = stamp.strftime("%Y-%m-%dT%H:%M:%SZ")
    core = (
        f'{_XML_HEAD}<cp:coreProperties xmlns:cp="http://schemas.openxmlformats.org/package/2006/metadata/'
        'core-properties" xmlns:dc="http://purl.org/dc/elements/1.1/" xmlns:dcterms="http://purl.org/dc/terms/" '
        'xmlns:dcmitype="http://purl.org/dc/dcmitype/" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
        + (f"<dc:title>{_escape(title)}</dc:title>" if title else "")
        + f"<dc:creator>{_escape(creator)}</dc:creator><cp:lastModifiedBy>{_escape(creator)}</cp:lastModifiedBy>"
        f'<dcterms:created xsi:type="dcterms:W3CDTF">{when}</dcterms:created><dcterms:modified '
        f'xsi:type="dcterms:W3CDTF">{when}</dcterms:modified></cp:coreProperties>'
    )
    parts = "".join(f"<vt:lpstr>{_escape(name)}</vt:lpstr>" for name in sheets)
    app = (
        f'{_XML_HEAD}<Properties xmlns="http://schemas.openxmlformats.org/officeDocument/2006/extended-properties" '
        'xmlns:vt="http://schemas.openxmlformats.org/officeDocument/2006/docPropsVTypes"><Application>Microsoft Excel'
        '</Application><DocSecurity>0</DocSecurity><ScaleCrop>false</ScaleCrop><HeadingPairs><vt:vector size="2" '
        'baseType="variant"><vt:variant><vt:lpstr>Worksheets</vt:lpstr></vt:variant><vt:variant>'
        f'<vt:i4>{n}</vt:i4></vt:variant></vt:vector></HeadingPairs><TitlesOfParts><vt:vector size="{n}" '
        f'baseType="lpstr">{parts}</vt:vector></TitlesOfParts><LinksUpToDate>false</LinksUpToDate><SharedDoc>false'
        "</SharedDoc><HyperlinksChanged>false</HyperlinksChanged><AppVersion>12.0000</AppVersion></Properties>"
    )
    return {
        "[Content_Types].xml": types,
        "_rels/.rels": root_rels,
        "docProps/app.xml": app,
        "docProps/core.xml": core,
        "xl/workbook.xml": _workbook_xml(sheets),
        "xl/_rels/workbook.xml.rels": book_rels,
    }


class _Archive:
    """A zip archive (PKWARE APPNOTE 6.3) written into memory, each member deflated by ISA-L
    (:mod:`isal.isal_zlib`: a raw deflate stream any zip reader inflates, at about a sixth of zlib's
    CPU at level 1 for the same size; docs/decisions.md). Every member carries the fixed time stamp
    1980-01-01 00:00 and mode 0600, and its sizes in its local header (no data descriptor)."""

    _DOS_DATE, _DOS_TIME = (0 << 9) | (1 << 5) | 1, 0  # 1980-01-01 00:00:00

    def __init__(self) -> None:
        self._chunks: list[bytes] = []
        self._offset = 0
        self._central: list[bytes] = []

    def member(self, name: str, pieces: str | Iterable[str]) -> None:
        """Add member ``name``: the UTF-8 text of ``pieces`` (a string, or strings in order), deflated."""
        compressor = isal_zlib.compressobj(_DEFLATE_LEVEL, isal_zlib.DEFLATED, -15)  # -15: raw deflate
        crc, size, data = 0, 0, []
        for piece in [pieces] if isinstance(pieces, str) else pieces:
            raw = piece.encode("utf-8")
            crc, size = zlib.crc32(raw, crc), size + len(raw)
            data.append(compressor.compress(raw))
        data.append(compressor.flush())
        packed = sum(map(len, data))
        if max(size, packed, self._offset) >= 0xFFFFFFFF:
            raise ValueError(f"{name}: {size:,} bytes, too large for a zip member without zip64")
        encoded = name.encode("ascii")
        fields = (20, 0, 8, self._DOS_TIME, self._DOS_DATE, crc, packed, size, len(encoded))
        header = struct.pack("<IHHHHHIIIHH", 0x04034B50, *fields, 0) + encoded
        self._central.append(
            struct.pack("<IH", 0x02014B50, 0x0314)
            + struct.pack("<HHHHHIIIH", *fields)
            + struct.pack("<HHHHII", 0, 0, 0, 0, 0o600 << 16, self._offset)
            + encoded
        )
        self._chunks += [header, *data]
        self._offset += len(header) + packed

    def getvalue(self) -> bytes:
        """The archive's bytes: its members, then the central directory and its end record."""
        directory = b"".join(self._central)
        n = len(self._central)
        end = struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, n, n, len(directory), self._offset, 0)
        return b"".join([*self._chunks, directory, end])


def workbook_bytes(
    sheets: Mapping[str, pd.DataFrame],
    *,
    fills: Mapping[str, Fill] | None = None,
    stamp: dt.datetime = dt.datetime(1980, 1, 1),
    title: str = "",
    creator: str = "wheelmaint",
) -> bytes:
    """An .xlsx workbook with one sheet per table (module docstring).

    Parameters
    ----------
    sheets
        Sheet name -> table, in order.
    fills
        Column name -> function giving a cell's fill colour [RGB hex] from its text (None: no fill).
    stamp
        The workbook's created and modified date (naive, read as UTC).
    title, creator
        Document properties.

    Returns
    -------
    bytes
        The .xlsx file.
    """
    styles: dict[str, int] = {}  # fill colour -> style index, in order of first use
    archive = _Archive()
    parts = _package_parts(sheets, stamp, title, creator)
    for name in ("[Content_Types].xml", "_rels/.rels", "docProps/app.xml", "docProps/core.xml"):
        archive.member(name, parts[name])
    archive.member("xl/workbook.xml", parts["xl/workbook.xml"])
    archive.member("xl/_rels/workbook.xml.rels", parts["xl/_rels/workbook.xml.rels"])
    for k, (name, frame) in enumerate(sheets.items()):
        archive.member(f"xl/worksheets/sheet{k + 1}.xml", _sheet_parts(name, frame, fills or {}, styles, k == 0))
    archive.member("xl/styles.xml", _styles_xml(styles))
    return archive.getvalue()
