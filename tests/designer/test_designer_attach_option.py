"""``fsc designer FILE --attach HOST:PORT``: the window opens attached to the running
controller (here rendered with --screenshot, which waits for its steps); a bad address is
refused on the terminal with exit 2."""

from __future__ import annotations

import threading

from click.testing import CliRunner
from PySide6.QtGui import QColor, QImage

from fsc.cli.designer import command
from fsc.designer.app import main
from fsc.designer.attach import COLOURS
from fsc.link import Publisher
from fsc.link.protocol import hello_for
from fsc.trace import StepRecord


def test_a_bad_address_is_refused_before_any_window(tmp_path):
    result = CliRunner().invoke(command, ["--attach", "robot:notaport"])
    assert result.exit_code == 2
    assert "--attach" in result.output and "expected HOST:PORT" in result.output


def test_the_window_opens_following_the_controller(qapp, tmp_path, striker_file, settings):
    from fsc.app.design import open_design

    opened = open_design(striker_file)
    with Publisher(0, hello_for(opened.machine, file=striker_file, period=0.025)) as robot:
        def play() -> None:  # the robot steps once the designer is there
            if robot.wait_for_viewers(1, timeout=60):
                for step in range(3):
                    robot.publish(StepRecord(step, "KickState", ("KickState",), ("Kick",),
                                             None, (("BallUnknownT", False),)), None)

        player = threading.Thread(target=play, daemon=True)
        player.start()
        out = tmp_path / "attached.png"
        assert main(striker_file, out, recovery_dir=tmp_path / "recovery", settings=settings,
                    attach=[f"127.0.0.1:{robot.port}"]) == 0
        player.join(60)
    colour = QColor(COLOURS[0]).rgb()
    picture = QImage(str(out))
    found = sum(1 for x in range(0, picture.width(), 3) for y in range(0, picture.height(), 3)
                if picture.pixel(x, y) == colour)
    assert found > 20  # the robot's frame around KickState and its swatch, in its colour
