"""Every file a user writes is read as UTF-8 (a byte-order mark dropped), and any other
encoding is one line naming the file and what to do, exit status 2: YAML (machine parameters,
targets, study configs, design spaces), CSV (signals, profiles) and xt28's own JSON read back."""

import pytest

from xt28_cli.main import main
from xt28_common.errors import InputError
from xt28_common.text_file import read_text
from xt28_common.yaml_file import read_yaml
from xt28_sim.model.params import default_params_path

ENCODINGS = {  # how an editor may have saved the file -> what the error says it found
    "utf-16": "UTF-16 text (as some Windows editors save it)",
    "utf-16-be": "not UTF-8 text",  # no byte-order mark: only where it stops being UTF-8
    "utf-32": "UTF-32 text",
    "latin-1": "not UTF-8 text (byte 0xe4",
}


def saved(path, text: str, encoding: str):
    path.write_bytes(text.encode(encoding))
    return path


@pytest.mark.parametrize("encoding", list(ENCODINGS))
def test_the_reader_names_the_encoding(tmp_path, encoding):
    path = saved(tmp_path / "f.yaml", "# Lastbilsdäck\na: 1\n", encoding)
    with pytest.raises(InputError) as error:
        read_text(path)
    message = str(error.value)
    assert message.startswith(f"{path}: ") and ENCODINGS[encoding] in message
    assert message.endswith("save it as UTF-8") and "\n" not in message


def test_utf8_with_or_without_a_byte_order_mark_is_read(tmp_path):
    for encoding in ("utf-8", "utf-8-sig"):
        assert read_yaml(saved(tmp_path / "f.yaml", "a: [1, 2]\n", encoding)) == {"a": [1, 2]}


def test_yaml_that_does_not_parse_is_one_line_with_its_place(tmp_path):
    path = saved(tmp_path / "f.yaml", "a: [1,\nb: 2\n", "utf-8")
    with pytest.raises(InputError, match=r"f.yaml: not valid YAML at line \d+, column \d+: "):
        read_yaml(path)


def _runs(tmp_path):
    """Each command that reads a file the user wrote, with that file (encoding applied)."""
    machine = default_params_path().read_text(encoding="utf-8")
    study = (
        "name: x\nproblems: [passive]\n"
        "terrains: {track: {terrain: track, speed_m_s: 1.0, duration_s: 20.0}}\n"
    )
    return {
        "params": ("p.yaml", machine, ["simulate", "--speed", "0.5", "--duration", "1",
                                       "--params", "{}", "--out", str(tmp_path / "o")]),
        "targets": ("t.yaml", "runs: {}\n", ["calibrate", "--targets", "{}", "--fit",
                                            "tire.radius_m=0.6:0.7", "--out", str(tmp_path / "c")]),
        "study config": ("s.yaml", study, ["study", "--config", "{}", "--out",
                                           str(tmp_path / "s")]),
        "design spaces": ("d.yaml", "passive: {}\n", ["study", "--config", "DESIGN", "--out",
                                                     str(tmp_path / "d")]),
        "signal CSV": ("a.csv", "t,az\n0,1\n", ["metrics", "{}"]),
        "profile CSV": ("z.csv", "x,z_left,z_right\n0,0,0\n", [
            "simulate", "--speed", "0.5", "--duration", "1", "--profile", "{}", "--out",
            str(tmp_path / "z")]),
    }  # fmt: skip


@pytest.mark.parametrize("encoding", ["utf-16", "latin-1"])
@pytest.mark.parametrize("which", ["params", "targets", "study config", "design spaces",
                                   "signal CSV", "profile CSV"])  # fmt: skip
def test_every_input_file_in_another_encoding_is_a_one_line_error(tmp_path, capsys, which,
                                                                  encoding):  # fmt: skip
    """The reported crashes (--params, --targets, study --config: a traceback, exit 1) and their
    neighbours."""
    name, text, args = _runs(tmp_path)[which]
    text = "# Lastbilsdäck\n" + text if name.endswith("yaml") else text.replace("t,", "tid_ä,")
    path = saved(tmp_path / name, text, encoding)
    if "DESIGN" in args:  # a study config naming a design-space file in that encoding
        config = tmp_path / "with_spaces.yaml"
        config.write_text(_runs(tmp_path)["study config"][1] + f"design_spaces: {path}\n")
        args = [str(config) if a == "DESIGN" else a for a in args]
    assert main([a.replace("{}", str(path)) for a in args]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(path) in err and "save it as UTF-8" in err, err
