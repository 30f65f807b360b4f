# Finding the delone CLI, listing its operations, and running a job in a child process with
# JSON progress lines (`--progress=json` on stderr) and cancellation by SIGINT.
import json
import os
import queue
import shutil
import signal
import stat
import subprocess
import threading

HERE = os.path.dirname(os.path.abspath(__file__))


class EngineError(Exception):
    pass


def find_cli(prefs=None):
    """The path of the delone command: the preference, the bundled one, or the PATH."""
    candidates = []
    configured = getattr(prefs, "engine_path", "") if prefs else ""
    if configured:
        configured = os.path.abspath(os.path.expanduser(configured))
        candidates.append(os.path.join(configured, "bin", "delone") if os.path.isdir(configured) else configured)
    else:
        candidates.append(os.path.join(HERE, "bin", "delone"))
        found = shutil.which("delone")
        if found:
            candidates.append(found)
    for c in candidates:
        if os.path.isfile(c):
            # Zip installs drop the executable bit.
            if not os.access(c, os.X_OK):
                os.chmod(c, os.stat(c).st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
            return c
    if configured:
        raise EngineError(f"Delone engine not found at '{configured}' (set it in the add-on preferences)")
    raise EngineError("Delone engine not found: it is neither bundled in the add-on nor on the PATH "
                      "(set its path in the add-on preferences)")


def base_command(prefs=None):
    cmd = [find_cli(prefs)]
    plugins = getattr(prefs, "plugin_path", "") if prefs else ""
    if plugins:
        cmd += ["--plugin-dir", os.path.abspath(os.path.expanduser(plugins))]
    return cmd


_cache = {}


def operations(prefs=None, refresh=False):
    """The engine's operations with their schemas (`delone ops --json`), cached per command."""
    cmd = base_command(prefs)
    key = tuple(cmd)
    if refresh or key not in _cache:
        try:
            out = subprocess.run(cmd + ["ops", "--json"], capture_output=True, text=True, timeout=60)
        except OSError as e:
            raise EngineError(f"cannot run the Delone engine '{cmd[0]}': {e}")
        if out.returncode != 0:
            raise EngineError(last_error(out.stderr) or f"'delone ops' failed with exit code {out.returncode}")
        _cache[key] = json.loads(out.stdout)
    return _cache[key]


def last_error(stderr_text):
    """The engine's own message ("delone: error: ...") from its stderr, if any."""
    lines = [l for l in stderr_text.splitlines() if l.strip()]
    for line in reversed(lines):
        if line.startswith("delone: error: "):
            return line[len("delone: error: "):]
        if line.startswith("{"):
            try:
                j = json.loads(line)
                if j.get("type") == "done" and j.get("message"):
                    return j["message"]
            except ValueError:
                pass
    return lines[-1] if lines else ""


class Job:
    """One `delone run` in a child process. poll() drains progress; cancel() sends SIGINT,
    which the CLI turns into a clean cancellation (no output written)."""

    def __init__(self, command):
        self.command = command
        self.fraction = 0.0
        self.stage = "starting"
        self.logs = []
        self._lines = queue.Queue()
        self._stderr = []
        try:
            self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        except OSError as e:
            raise EngineError(f"cannot run the Delone engine '{command[0]}': {e}")
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self._stdout = ""

    def _read(self):
        for line in self.process.stderr:
            self._lines.put(line)

    def poll(self):
        """Processes pending progress lines; returns the exit code, or None while running."""
        while True:
            try:
                line = self._lines.get_nowait()
            except queue.Empty:
                break
            self._stderr.append(line)
            if line.startswith("{"):
                try:
                    j = json.loads(line)
                except ValueError:
                    continue
                if j.get("type") == "progress":
                    self.fraction, self.stage = j.get("fraction", 0.0), j.get("stage", "")
                elif j.get("type") == "log":
                    self.logs.append((j.get("level", "info"), j.get("message", "")))
        code = self.process.poll()
        if code is not None:
            self._reader.join(timeout=5)
            while not self._lines.empty():
                self._stderr.append(self._lines.get_nowait())
        return code

    def wait(self):
        while True:
            code = self.poll()
            if code is not None:
                return code
            try:
                self.process.wait(timeout=0.05)
            except subprocess.TimeoutExpired:
                pass

    def cancel(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()

    def error(self):
        return last_error("".join(self._stderr))
