#!/usr/bin/env python3
"""Check the dataset that `tractive map` wrote, as a Python user reads it, and compare runs.

For each DIR, both tables (`points`, `gradeability`) are read as hive-partitioned Parquet
datasets twice, as deploy/README.md documents it: with polars
(`pl.scan_parquet(DIR + "/points", hive_partitioning=True)`) and with pyarrow
(`pyarrow.dataset.dataset(DIR + "/points", partitioning="hive")`, converted to pandas), and
checked:

- every file in a table's folder is a part, `soil=<id>/part-<I>-of-<N>.parquet` (anything
  else, a staging file say, is one a reader would take or fail on);
- both readers see the same rows (count, and the same `point_id`s resp. `group_id`s);
- `point_id` is unique and equals the union of the manifest's `shard_points` (and, if the
  manifest has `shard_groups`, `group_id` is unique and equals their union);
- every column stored in the files (all but the hive partition keys) carries a `unit`
  entry in its Arrow field metadata.

With more than one DIR, the tables of DIR2... are compared with DIR's after sorting by
`point_id` (points) resp. `group_id` (gradeability): same columns and dtypes, equal row for
row, floats bit for bit (NaN equals NaN with the same bits, 0.0 differs from -0.0). The first
differing row is printed. Exit status 1 on any failure, 0 otherwise.

With `--readable`, only the files and the two readers are checked (the same rows, whatever
is there): for a folder whose shards are not all in, such as one a shard was killed in.

Usage: check_map.py [--readable] DIR [DIR2 ...]
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq

# Each table and the integer column its rows are identified and sorted by.
TABLES = {"points": "point_id", "gradeability": "group_id"}


class CheckError(Exception):
    pass


def hive_keys(table_dir: Path, files: list[Path]) -> list[str]:
    """The partition keys: the `key=value` folder names between the table folder and its files."""
    keys: list[str] = []
    for f in files:
        for part in f.relative_to(table_dir).parts[:-1]:
            if "=" not in part:
                raise CheckError(f"{f}: folder {part!r} is not a hive partition (key=value)")
            key = part.split("=", 1)[0]
            if key not in keys:
                keys.append(key)
    return keys


def check_units(table: str, files: list[Path], keys: list[str]) -> None:
    """Every stored column but the partition keys has field metadata `unit`; all files agree."""
    first = None
    for f in files:
        schema = pq.read_schema(f)
        missing = [
            fld.name for fld in schema
            if fld.name not in keys and b"unit" not in (fld.metadata or {})
        ]
        if missing:
            raise CheckError(f"{table}: {f.name}: no `unit` field metadata on {missing}")
        shape = [(fld.name, str(fld.type), (fld.metadata or {}).get(b"unit")) for fld in schema]
        if first is None:
            first = (f, shape)
        elif shape != first[1]:
            raise CheckError(
                f"{table}: {f} and {first[0]} differ in columns, types or units:\n"
                f"  {shape}\n  {first[1]}"
            )


PART = re.compile(r"soil=[^/]+/part-[0-9]+-of-[0-9]+\.parquet")


def check_files(table_dir: Path) -> None:
    """Every file under a table's folder is a part file (hidden ones included)."""
    for f in sorted(table_dir.rglob("*")):
        if f.is_file() and not PART.fullmatch(f.relative_to(table_dir).as_posix()):
            raise CheckError(f"{f}: not a part file, in a folder that hive readers list")


def read_polars(table_dir: Path) -> pl.DataFrame:
    return pl.scan_parquet(str(table_dir), hive_partitioning=True).collect()


def read_pandas(table_dir: Path) -> pd.DataFrame:
    dataset = ds.dataset(str(table_dir), partitioning="hive")
    return dataset.to_table().to_pandas()


def check_readable(out: Path) -> None:
    """The files of each table are parts, and polars and pyarrow read the same rows."""
    for table, id_col in TABLES.items():
        table_dir = out / table
        if not table_dir.is_dir():
            print(f"{table_dir}: no folder yet")
            continue
        check_files(table_dir)
        if not any(table_dir.rglob("*.parquet")):
            print(f"{table_dir}: no part yet")
            continue
        df, pdf = read_polars(table_dir), read_pandas(table_dir)
        pl_ids = sorted(df[id_col].to_list())
        pd_ids = sorted(int(v) for v in pdf[id_col].tolist())
        if pl_ids != pd_ids:
            raise CheckError(f"{table}: polars reads {len(pl_ids)} rows, pyarrow {len(pd_ids)}, "
                             f"or other {id_col}s")
        print(f"{table_dir}: {df.height} rows, polars = pyarrow")


def check_dir(out: Path) -> tuple[dict, dict[str, pl.DataFrame]]:
    """Checks one map output; returns its manifest and its tables as polars read them."""
    manifest_path = out / "manifest.json"
    if not manifest_path.is_file():
        raise CheckError(f"{out}: no manifest.json")
    manifest = json.loads(manifest_path.read_text())
    for key, kind in (("parameters_sha256", str), ("shards", int), ("points", int),
                      ("shard_points", list)):
        if not isinstance(manifest.get(key), kind):
            raise CheckError(f"{manifest_path}: `{key}` missing or not a {kind.__name__}")
    shard_points = manifest["shard_points"]
    if len(shard_points) != manifest["shards"]:
        raise CheckError(
            f"{manifest_path}: {len(shard_points)} shard_points lists for "
            f"{manifest['shards']} shards"
        )
    listed = [int(p) for shard in shard_points for p in shard]
    expected_ids = sorted(set(listed))
    if len(expected_ids) != len(listed):
        raise CheckError(f"{manifest_path}: a point id is listed in more than one shard")
    if len(expected_ids) != manifest["points"]:
        raise CheckError(
            f"{manifest_path}: shard_points hold {len(expected_ids)} points, `points` says "
            f"{manifest['points']}"
        )

    frames: dict[str, pl.DataFrame] = {}
    for table, id_col in TABLES.items():
        table_dir = out / table
        check_files(table_dir)
        files = sorted(table_dir.rglob("*.parquet"))
        if not files:
            raise CheckError(f"{table_dir}: no Parquet files")
        keys = hive_keys(table_dir, files)
        check_units(table, files, keys)

        df = read_polars(table_dir)
        pdf = read_pandas(table_dir)
        for reader, cols in (("polars", df.columns), ("pyarrow", list(pdf.columns))):
            for c in [id_col, *keys]:
                if c not in cols:
                    raise CheckError(f"{table}: no column {c!r} in the {reader} reading ({cols})")
        if set(df.columns) != set(pdf.columns):
            raise CheckError(
                f"{table}: polars columns {df.columns} differ from pyarrow's {list(pdf.columns)}"
            )
        if df.height != len(pdf):
            raise CheckError(f"{table}: polars reads {df.height} rows, pyarrow {len(pdf)}")
        if not df[id_col].dtype.is_integer():
            raise CheckError(f"{table}: {id_col} is {df[id_col].dtype}, not an integer")
        if df[id_col].null_count():
            raise CheckError(f"{table}: null {id_col}")
        pl_ids = sorted(df[id_col].to_list())
        pd_ids = sorted(int(v) for v in pdf[id_col].tolist())
        if pl_ids != pd_ids:
            raise CheckError(f"{table}: polars and pyarrow read different {id_col} values")
        for key in keys:
            pl_key = sorted(str(v) for v in df[key].to_list())
            pd_key = sorted(str(v) for v in pdf[key].tolist())
            if pl_key != pd_key:
                raise CheckError(f"{table}: polars and pyarrow read different {key} partitions")

        if table == "points":
            if len(set(pl_ids)) != len(pl_ids):
                dup = df.filter(pl.col(id_col).is_duplicated())[id_col].unique().sort()
                raise CheckError(f"points: duplicated point_id, e.g. {dup.head(5).to_list()}")
            if pl_ids != expected_ids:
                extra = sorted(set(pl_ids) - set(expected_ids))
                missing = sorted(set(expected_ids) - set(pl_ids))
                raise CheckError(
                    f"points: point_ids differ from the manifest's shard_points: "
                    f"{len(missing)} missing (e.g. {missing[:5]}), {len(extra)} not listed "
                    f"(e.g. {extra[:5]})"
                )
        if table == "gradeability" and isinstance(manifest.get("shard_groups"), list):
            # The manifest may also list the groups (gradeability rows) of each shard.
            groups = [int(g) for shard in manifest["shard_groups"] for g in shard]
            if len(set(pl_ids)) != len(pl_ids) or pl_ids != sorted(groups):
                raise CheckError(
                    f"gradeability: group_ids ({len(pl_ids)}, {len(set(pl_ids))} distinct) "
                    f"differ from the manifest's shard_groups ({len(groups)})"
                )
        frames[table] = df
        print(f"{out}/{table}: {df.height} rows, {len(files)} files, partitions {keys}, "
              f"polars = pyarrow, units ok")
    return manifest, frames


def sort_key(df: pl.DataFrame, id_col: str) -> list[str]:
    """The id column first, then every other sortable column: a total order for the rows."""
    rest = [
        c for c, t in df.schema.items()
        if c != id_col and (t.is_numeric() or t in (pl.String, pl.Boolean, pl.Categorical))
    ]
    return [id_col, *rest]


def bits(s: pl.Series) -> pl.Series:
    """A float column as the unsigned integers with its bit patterns (nulls stay null)."""
    arr = s.rechunk().to_arrow()
    if isinstance(arr, pa.ChunkedArray):
        arr = arr.combine_chunks()
    width = arr.type.bit_width
    return pl.Series(s.name, arr.view(pa.uint64() if width == 64 else pa.uint32() if width == 32
                                      else pa.uint16()))


def differing(a: pl.Series, b: pl.Series) -> pl.Series:
    """Per row: True where the values differ (floats bitwise, nulls equal to nulls)."""
    if a.dtype.is_float():
        a, b = bits(a), bits(b)
    if a.dtype.is_nested() or a.dtype == pl.Object:
        # Compared as Python values (a NaN inside a list differs from itself here).
        return pl.Series([x != y for x, y in zip(a.to_list(), b.to_list(), strict=True)],
                         dtype=pl.Boolean)
    return ~(a.eq_missing(b)).fill_null(False)


def show(s: pl.Series, i: int) -> str:
    """Row i of a column, exactly: floats as repr and bit pattern."""
    v = s[i]
    if s.dtype.is_float() and v is not None:
        return f"{v!r} (bits {bits(s.slice(i, 1))[0]:#x})"
    return repr(v)


def compare(base: Path, run0: tuple, other: Path, run: tuple) -> list[str]:
    """The differences of the map output `other` from `base`, as messages."""
    errors = []
    (m0, frames0), (m, frames) = run0, run
    for key in ("parameters_sha256", "points"):
        if m0[key] != m[key]:
            errors.append(f"{other}: manifest {key} {m[key]!r} differs from {base}'s {m0[key]!r}")
    for table, id_col in TABLES.items():
        a, b = frames0[table], frames[table]
        if a.schema != b.schema:
            errors.append(f"{other}/{table}: schema {dict(b.schema)} differs from {base}'s "
                          f"{dict(a.schema)}")
            continue
        if a.height != b.height:
            errors.append(f"{other}/{table}: {b.height} rows, {base} has {a.height}")
            continue
        order = sort_key(a, id_col)
        a = a.sort(order, nulls_last=True)
        b = b.sort(order, nulls_last=True)
        diff = pl.Series([False] * a.height)
        bad_cols = []
        for c in a.columns:
            d = differing(a[c], b[c])
            if d.any():
                bad_cols.append(c)
                diff = diff | d
        if bad_cols:
            i = int(diff.arg_true()[0])
            cells = "".join(
                f"\n  {c}: {show(a[c], i)} in {base}, {show(b[c], i)} in {other}"
                for c in bad_cols if differing(a[c].slice(i, 1), b[c].slice(i, 1)).any()
            )
            with pl.Config(tbl_cols=-1, tbl_width_chars=200, fmt_str_lengths=60):
                errors.append(
                    f"{other}/{table}: {int(diff.sum())} rows differ from {base} (columns "
                    f"{bad_cols}); first at sorted row {i}, {id_col}={a[id_col][i]}:{cells}\n"
                    f"{base}:\n{a.slice(i, 1)}\n{other}:\n{b.slice(i, 1)}"
                )
        else:
            print(f"{other}/{table}: {b.height} rows identical to {base}")
    return errors


def main() -> int:
    args = sys.argv[1:]
    readable_only = bool(args) and args[0] == "--readable"
    if readable_only:
        args = args[1:]
    if not args:
        print("usage: check_map.py [--readable] DIR [DIR2 ...]", file=sys.stderr)
        return 2
    dirs = [Path(a) for a in args]
    if readable_only:
        failed = False
        for d in dirs:
            try:
                check_readable(d)
            except CheckError as e:
                print(f"check_map: {d}: {e}", file=sys.stderr)
                failed = True
        return 1 if failed else 0
    checked = []
    failed = False
    for d in dirs:
        try:
            checked.append((d, check_dir(d)))
        except CheckError as e:
            print(f"check_map: {d}: {e}", file=sys.stderr)
            failed = True
    if failed:
        return 1
    base, run0 = checked[0]
    for other, run in checked[1:]:
        for e in compare(base, run0, other, run):
            print(f"check_map: {e}", file=sys.stderr)
            failed = True
    if failed:
        return 1
    print(f"check_map: {len(dirs)} map outputs checked"
          + (f", {len(dirs) - 1} identical to {base}" if len(dirs) > 1 else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
