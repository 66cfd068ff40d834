"""Spoken text as a WAV file, by espeak-ng (https://github.com/espeak-ng/espeak-ng) when it is on PATH.

espeak-ng 1.51 writes the same bytes for the same text, voice and rate (no time in its WAV
header), so a spoken description is as deterministic as its text.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

PROGRAM = "espeak-ng"


@lru_cache(maxsize=1)
def espeak_version() -> str | None:
    """espeak-ng's version line, or None when it is not on PATH (or does not run)."""
    exe = shutil.which(PROGRAM)
    if exe is None:
        return None
    try:
        done = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=30, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.split("Data at")[0].strip() or "espeak-ng"


def speak_wav(text: str, *, voice: str = "en", words_per_minute: int = 160) -> bytes:
    """``text`` spoken by espeak-ng as WAV bytes (mono, 22050 Hz, 16 bit).

    Raises OSError when espeak-ng is missing or fails (its message included)."""
    exe = shutil.which(PROGRAM)
    if exe is None:
        raise OSError(f"{PROGRAM} is not on PATH")
    with tempfile.TemporaryDirectory(prefix="tactilemake-speech-") as tmp:
        wav = Path(tmp) / "speech.wav"
        words = Path(tmp) / "speech.txt"
        words.write_text(text, encoding="utf-8")
        cmd = [exe, "-v", voice, "-s", str(words_per_minute), "-f", str(words), "-w", str(wav)]
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        except subprocess.SubprocessError as exc:
            raise OSError(f"{PROGRAM} did not finish: {exc}") from None
        if done.returncode != 0 or not wav.exists():
            raise OSError(f"{PROGRAM} failed: {(done.stderr or done.stdout).strip() or done.returncode}")
        return wav.read_bytes()
