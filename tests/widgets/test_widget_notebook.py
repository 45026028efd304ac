"""The widgets' figure is a real cell output in a headless Jupyter kernel (as nbval and nbgrader run it).

A notebook built here is executed with nbclient in a temporary directory; the iopub messages are recorded.
The figure must arrive as display_data with image/png and a display id, slider changes must send
update_display_data to that id (not new outputs, and not only into an ipywidgets Output widget), and the
saved notebook and its HTML export must carry the final figure. A second test plays the browser: it moves a
slider with a comm message, as JupyterLab does when a student drags it, and expects the figure update.
"""

import base64
import io
import os
import time

import nbformat
import numpy as np
import PIL.Image
import pytest
from nbclient import NotebookClient

pytestmark = pytest.mark.slow

CELLS = [
    "import robodyn as rd\nfrom robodyn import widgets\n"
    "w = widgets.mass_matrix_ellipse(rd.robots.rp_arm())\nw",
    "w.set(theta2=2.5)",
    "w.sliders['theta2'].value = 0.5",
    "t = widgets.task_space_ellipse(rd.robots.rp_arm())\ndisplay(t)\nt.set(theta2=0.01)",
    "widgets.task_space_ellipse(rd.robots.planar_2r())",
]
IMAGE = "image/png"
VIEW = "application/vnd.jupyter.widget-view+json"


def kernel_env():
    """This process's environment without a matplotlib backend override: the kernel runs as a student's."""
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    return env


class RecordingClient(NotebookClient):
    """nbclient's executor, keeping every iopub message with the index of the cell that caused it."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.messages = []

    def process_message(self, msg, cell, cell_index):
        self.messages.append((cell_index, msg["msg_type"], msg["content"]))
        return super().process_message(msg, cell, cell_index)


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    path = tmp_path_factory.mktemp("widget_notebook") / "widgets.ipynb"
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(src) for src in CELLS]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)
    nb = nbformat.read(path, as_version=4)
    client = RecordingClient(nb, timeout=120, kernel_name="python3",
                             resources={"metadata": {"path": str(path.parent)}})
    client.execute(env=kernel_env())
    nbformat.write(nb, path)
    return nbformat.read(path, as_version=4), client.messages


def figure_messages(messages, cell):
    return [(t, c) for i, t, c in messages if i == cell and IMAGE in c.get("data", {})]


def png(data) -> PIL.Image.Image:
    return PIL.Image.open(io.BytesIO(base64.b64decode(data)))


def test_displaying_a_widget_shows_its_sliders_then_the_figure_with_a_display_id(executed):
    nb, messages = executed
    outputs = nb.cells[0].outputs
    assert [o.output_type for o in outputs] == ["display_data", "display_data"]
    assert VIEW in outputs[0].data and "sliders: theta1 = 0" in outputs[0].data["text/plain"]
    assert IMAGE in outputs[1].data
    (kind, content), = figure_messages(messages, 0)
    assert kind == "display_data" and content["transient"]["display_id"]


def test_slider_changes_update_the_figure_in_place_not_as_new_outputs(executed):
    nb, messages = executed
    (_, shown), = figure_messages(messages, 0)
    display_id = shown["transient"]["display_id"]
    for cell in (1, 2):
        (kind, content), = figure_messages(messages, cell)
        assert kind == "update_display_data" and content["transient"]["display_id"] == display_id
        assert nb.cells[cell].outputs == []
    (_, last), = figure_messages(messages, 2)
    assert "theta2 = 0.500 m" in last["data"]["text/plain"]
    saved = nb.cells[0].outputs[1].data
    assert saved[IMAGE] == last["data"][IMAGE] != shown["data"][IMAGE]  # the notebook keeps the last figure
    image = png(saved[IMAGE])
    assert image.size == (720, 344) and np.asarray(image).std() > 10


def test_near_singular_figure_is_kept_with_its_message(executed):
    nb, messages = executed
    kinds = [kind for kind, _ in figure_messages(messages, 3)]
    assert kinds == ["display_data", "update_display_data"]
    figure = [o for o in nb.cells[3].outputs if IMAGE in o.get("data", {})]
    assert len(figure) == 1 and "Near a singular configuration" in figure[0].data["text/plain"]


def test_a_widget_as_the_cells_last_value_is_displayed_the_same_way(executed):
    nb, _ = executed
    outputs = nb.cells[4].outputs
    assert [o.output_type for o in outputs] == ["display_data", "display_data"]
    assert VIEW in outputs[0].data and IMAGE in outputs[1].data
    assert "planar 2R" in outputs[1].data["text/plain"]


def test_no_cell_writes_to_stderr_or_fails(executed):
    nb, _ = executed
    for cell in nb.cells:
        for o in cell.outputs:
            assert o.output_type != "error", o
            assert not (o.output_type == "stream" and o.name == "stderr"), o.text


def test_html_export_keeps_the_final_figure(executed):
    from nbconvert import HTMLExporter

    nb, _ = executed
    html, _ = HTMLExporter().from_notebook_node(nb)
    final = nb.cells[0].outputs[1].data[IMAGE].replace("\n", "")
    assert f"data:image/png;base64,{final}" in html.replace("\n", "")


def test_dragging_a_slider_in_the_browser_updates_the_figure_display():
    """JupyterLab sends a comm_msg {method: update, state: {value}} when a slider moves; the kernel must
    answer with update_display_data for the figure's display id (JupyterLab routes it to that output)."""
    from jupyter_client.manager import start_new_kernel

    km, kc = start_new_kernel(kernel_name="python3", env=kernel_env())
    try:
        ids = []

        def hook(msg):
            if msg["msg_type"] == "stream":
                ids.append(msg["content"]["text"])

        reply = kc.execute_interactive(
            "import robodyn as rd\nfrom robodyn import widgets\n"
            "w = widgets.mass_matrix_ellipse(rd.robots.rp_arm())\ndisplay(w)\n"
            "print(w.sliders['theta2'].model_id, w.display_id)", output_hook=hook, timeout=60)
        assert reply["content"]["status"] == "ok"
        model_id, display_id = "".join(ids).split()
        data = {"method": "update", "state": {"value": 2.0}, "buffer_paths": []}
        msg = kc.session.msg("comm_msg", {"comm_id": model_id, "data": data})
        kc.shell_channel.send(msg)
        deadline = time.monotonic() + 30
        update = None
        while update is None and time.monotonic() < deadline:
            m = kc.get_iopub_msg(timeout=30)
            answers_the_move = m["parent_header"].get("msg_id") == msg["header"]["msg_id"]
            if m["msg_type"] == "update_display_data" and answers_the_move:
                update = m
        assert update is not None, "no update_display_data after the slider moved"
        assert update["content"]["transient"]["display_id"] == display_id
        assert "theta2 = 2.000 m" in update["content"]["data"]["text/plain"]
        assert IMAGE in update["content"]["data"]
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
