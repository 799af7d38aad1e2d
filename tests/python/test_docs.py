"""docs/python.md is tested like code: every ```python block runs as written, and the shell line
README and the page give for a first import runs too (with this build's module directory)."""

import os
import re
import subprocess
import sys
import unittest

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PYTHONPATH = os.environ["PYTHONPATH"]


def blocks(path, lang):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return re.findall(r"^```" + lang + r"\n(.*?)^```", text, flags=re.S | re.M)


class DocsTest(unittest.TestCase):
    def test_every_python_block_of_docs_python_md_runs(self):
        found = blocks(os.path.join(SOURCE, "docs", "python.md"), "python")
        self.assertGreaterEqual(len(found), 3)
        for code in found:
            r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               cwd=SOURCE, env=dict(os.environ, PYTHONPATH=PYTHONPATH))
            self.assertEqual(r.returncode, 0, f"{code}\n---\n{r.stderr}")

    def test_the_first_import_line_runs(self):
        for doc in ("README.md", os.path.join("docs", "python.md")):
            with open(os.path.join(SOURCE, doc), encoding="utf-8") as f:
                lines = [l for l in f.read().splitlines()
                         if l.startswith("PYTHONPATH=build/release/python /usr/bin/python3")]
            self.assertEqual(len(lines), 1, doc)
            cmd = lines[0].replace("PYTHONPATH=build/release/python", f"PYTHONPATH={PYTHONPATH}")
            r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, cwd=SOURCE)
            self.assertEqual(r.returncode, 0, f"{doc}: {cmd}\n{r.stderr}")


if __name__ == "__main__":
    unittest.main()
