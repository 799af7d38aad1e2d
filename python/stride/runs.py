"""Run folders and logs: what ``stride sim``, ``stride hw`` and ``stride evaluate`` write.

A run folder holds config.yaml (the resolved configuration), cycles.csv (one row per control
cycle), log.mcap (ROS 2 messages) and, once the run finished, summary.json. Values the run did not
measure are JSON null, read here as None (NaN in the cycles' arrays).
"""

import csv
import json
import os

import numpy as np

from . import _stride


def _column(values):
    """A column of text values as float64 when every entry is a number, else a list of str."""
    try:
        return np.array([float(v) if v not in ("", "nan", "null") else np.nan for v in values],
                        dtype=np.float64)
    except ValueError:
        return list(values)


class Run:
    """One run folder. ``summary`` is None for a run that did not finish (no summary.json)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.isdir(self.path):
            raise FileNotFoundError(f"{self.path}: no such run folder")
        config = os.path.join(self.path, "config.yaml")
        if not os.path.isfile(config):
            raise FileNotFoundError(f"{self.path}: not a run folder (no config.yaml)")
        with open(config, encoding="utf-8") as f:
            self.config_yaml = f.read()
        summary = os.path.join(self.path, "summary.json")
        self.summary = None
        if os.path.isfile(summary):
            with open(summary, encoding="utf-8") as f:
                try:
                    self.summary = json.load(f)
                except json.JSONDecodeError as e:
                    raise ValueError(f"{summary}: not valid JSON: {e}") from None

    @property
    def finished(self):
        return self.summary is not None

    def config(self):
        """config.yaml as nested dicts (Debian's python3-yaml)."""
        import yaml

        return yaml.safe_load(self.config_yaml)

    def scenario(self):
        """The run's resolved scenario, to run again."""
        return _stride._scenario_from_yaml(self.config_yaml, os.path.join(self.path, "config.yaml"))

    def cycles(self):
        """cycles.csv as {column: numpy array}, one entry per control cycle."""
        path = os.path.join(self.path, "cycles.csv")
        if not os.path.isfile(path):
            raise FileNotFoundError(f"{path}: no cycles.csv (a run without cycle logs)")
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise ValueError(f"{path}: empty file") from None
            rows = [r for r in reader]
        width = len(header)
        for i, r in enumerate(rows):
            if len(r) != width:
                # A run killed mid-write leaves a last partial line: keep what came before it.
                if i == len(rows) - 1:
                    rows = rows[:-1]
                    break
                raise ValueError(f"{path}: line {i + 2} has {len(r)} fields, the header {width}")
        cols = list(zip(*rows)) if rows else [[] for _ in header]
        return {name: _column(col) for name, col in zip(header, cols)}

    def log(self, topics=None):
        """log.mcap's messages (see :func:`read_log`)."""
        return read_log(os.path.join(self.path, "log.mcap"), topics)


def read_run(path):
    """A run folder (:class:`Run`)."""
    return Run(path)


def read_log(path, topics=None):
    """A log.mcap's ROS 2 messages, flattened as ``stride log export-csv`` does.

    Returns ``{topic: {column: numpy array (or list of str)}}``, with ``log_time_s`` per message.
    Raises ValueError if the file has problems (bad CRC, undecodable topics) and KeyError for a
    topic the file does not have. A file cut short by a killed writer reads up to its last
    complete chunk.
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no such log")
    result = _stride._read_log(path, list(topics or []))
    problems = [f"{t}: {p}" for t, p in result["problems"].items()] + result["file_problems"]
    if problems:
        raise ValueError(f"{path}: " + "; ".join(problems))
    out = {}
    for topic, table in result["topics"].items():
        out[topic] = {k: (v if isinstance(v, np.ndarray) else _column(v)) for k, v in table.items()}
    return out
