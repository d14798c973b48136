"""Type stubs of the extension module ``neusoga._neusoga`` (re-exported by ``neusoga``)."""

from os import PathLike
from typing import Any, Literal, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

StrPath = Union[str, PathLike]
ArrayLike = npt.ArrayLike
Segmenter = Literal["identity", "parts", "sam"]
Preset = Literal["default", "paper"]
Composition = Literal["sum", "smooth-union", "smooth_union", "r-union", "r_union"]

def edt(mask: ArrayLike, sampling: Union[None, float, Sequence[float]] = None) -> npt.NDArray[np.float32]:
    """The Euclidean distance of every nonzero pixel of a 2-D mask to the nearest zero pixel.

    As ``scipy.ndimage.distance_transform_edt(mask, sampling)``, equal to 1e-6 relative, but
    float32 (within 1 ulp of the correctly rounded distance). ``sampling``: the pixel spacing,
    one number or ``(row, col)``. A mask without any zero pixel is +inf everywhere (scipy
    measures it to a phantom pixel at (-1, 0)). A bool array is borrowed, whatever its strides;
    any other array is read as ``mask.astype(bool)`` (nonzero, NaN included, is object).
    Raises ``ValueError`` for a mask that is not 2-D or an invalid sampling.
    """

def squared_edt(mask: ArrayLike, sampling: Union[None, float, Sequence[float]] = None) -> npt.NDArray[np.float64]:
    """The squared distances of :func:`edt`, float64: exact integers with unit sampling."""

def signed_edt(mask: ArrayLike, sampling: Union[None, float, Sequence[float]] = None) -> npt.NDArray[np.float32]:
    """The signed distance, positive inside: ``edt(mask)`` on nonzero pixels and
    ``-edt(~mask)`` on zero pixels (never 0 at a pixel centre), float32."""

class Observation:
    """One observation: a binary mask, optionally the RGB image it came from, and its frame."""

    def __init__(self, mask: ArrayLike, *, image: Optional[npt.NDArray[np.uint8]] = None, name: str = "mask") -> None:
        """An observation of ``mask`` (2-D; nonzero is object) in pixel units, with an optional
        ``(rows, cols, 3)`` uint8 RGB ``image`` of the same size (for SAM)."""
    @property
    def mask(self) -> npt.NDArray[np.bool_]:
        """The object mask ``[row, col]`` (a new array each access)."""
    @property
    def image(self) -> Optional[npt.NDArray[np.uint8]]:
        """The RGB image ``(rows, cols, 3)``, or ``None``."""
    @property
    def frame(self) -> tuple[float, float, float, float, float, float]:
        """Pixel to world ``(a, b, c, d, e, f)``: ``x' = a x + b y + c``, ``y' = d x + e y + f``."""
    @property
    def name(self) -> str:
        """Where it came from: the file, with ``#ann=ID`` etc. for COCO selections."""
    @property
    def view(self) -> str:
        """``xy``, ``xz``, ``yz``, ``d1,1,1`` (3-D inputs), ``image`` (rasters), ``coco``."""
    @property
    def input_points(self) -> int:
        """Points of a cloud, vertices of a mesh or polygon, boundary pixels of a mask."""
    @property
    def warnings(self) -> list[str]:
        """What loading did that one may not expect, one sentence each."""

def load(
    path: StrPath,
    *,
    view: Union[str, Sequence[str]] = "xy",
    resolution: int = 512,
    trim: float = 0.0,
    threshold: int = 127,
    invert: bool = False,
    image: Optional[StrPath] = None,
    format: Optional[str] = None,
    ann_id: Optional[int] = None,
    image_id: Optional[int] = None,
    category: Optional[str] = None,
    limit: Optional[int] = None,
) -> list[Observation]:
    """Every observation of an input file, as ``neusoga run`` reads it: a mask image, a point
    cloud (.txt, .xyz, .ply), a mesh (.off, .obj, .ply) in each ``view``, or COCO annotations
    (``ann_id``, ``image_id``, ``category``/``limit``). The options are the command line's.

    Raises ``FileNotFoundError``/``OSError`` for a file that cannot be read, ``ValueError`` for
    one that holds no valid observation or for invalid options, ``TypeError`` for unknown ones.
    """

class Model:
    """An Implicit Area Spline model (``model.json``): kernel, composition, parts and rings.

    Immutable: edits return a new model. Pickled as its JSON. Equal when their JSON is.
    """

    @classmethod
    def from_json(cls, text: str) -> "Model":
        """A model from the text of a model.json (``ValueError`` when it is not one)."""
    @classmethod
    def load(cls, path: StrPath) -> "Model":
        """A model read from a model.json file."""
    def to_json(self) -> str:
        """The model.json text (shortest round-trip numbers: ``from_json(to_json())`` is exact)."""
    def save(self, path: StrPath) -> None:
        """Writes model.json atomically (a temporary file, then a rename)."""
    def sample(self, width: Optional[int] = None, height: Optional[int] = None, scale: float = 1.0) -> npt.NDArray[np.float64]:
        """G on a ``height`` x ``width`` grid (default: the model's image size times ``scale``),
        pixel (r, c) at model coordinates ((c + 1/2)/scale, (r + 1/2)/scale): ``neusoga eval``."""
    @overload
    def value(self, x: float, y: float) -> float: ...
    @overload
    def value(self, x: ArrayLike, y: ArrayLike) -> npt.NDArray[np.float64]: ...
    def value(self, x: Any, y: Any) -> Any:
        """G at (x, y), broadcast as numpy does; a float for two floats."""
    def gradient(self, x: ArrayLike, y: ArrayLike) -> npt.NDArray[np.float64]:
        """The gradient of G, shape ``broadcast(x, y).shape + (2,)``: (d/dx, d/dy)."""
    def hessian(self, x: ArrayLike, y: ArrayLike) -> npt.NDArray[np.float64]:
        """The Hessian of G, shape ``broadcast(x, y).shape + (2, 2)``."""
    @property
    def area(self) -> float:
        """The integral of G (the signed area of the control rings) for a sum; the area of
        {G >= 1/2} for a union composition."""
    @property
    def parts(self) -> list[list[npt.NDArray[np.float64]]]:
        """``parts[i][j]``: ring j of part i, an ``(n, 2)`` array of (x, y)."""
    @property
    def rings(self) -> list[npt.NDArray[np.float64]]:
        """Every control ring, parts in order."""
    @property
    def degree(self) -> int:
        """The kernel's B-spline degree d (G is C^d)."""
    @property
    def radius(self) -> float:
        """The kernel's support radius R = (d + 1) h / 2, px."""
    @property
    def composition(self) -> str:
        """``"sum"``, ``"smooth-union"`` or ``"r-union"``."""
    @property
    def image_size(self) -> Optional[tuple[int, int]]:
        """The observation's ``(width, height)``, or ``None``."""
    def with_vertex(self, part: int, ring: int, index: int, xy: tuple[float, float]) -> "Model":
        """A new model with one control vertex moved (``IndexError`` when it does not exist)."""
    def with_rings(self, part: int, rings: Sequence[ArrayLike]) -> "Model":
        """A new model with the rings of one part replaced (each an ``(n, 2)`` array)."""
    def level_set(self, width: Optional[int] = None, height: Optional[int] = None, scale: float = 1.0) -> list[npt.NDArray[np.float64]]:
        """The boundary F = 0 traced on the grid of :meth:`sample`: closed ``(n, 2)`` rings."""
    def analyze(self) -> dict[str, Any]:
        """analysis.json: exact invariants, symmetries, motifs, the structure graph."""

class Abstraction:
    """Everything one run of the pipeline produced."""

    @property
    def model(self) -> Model:
        """The symbolic model (model.json)."""
    @property
    def report(self) -> Optional[dict[str, Any]]:
        """report.json: IoU, Hausdorff, Betti numbers, parts, timings, warnings."""
    @property
    def topology(self) -> dict[str, Any]:
        """topology.json: components, holes, cores, voids."""
    @property
    def analysis(self) -> Optional[dict[str, Any]]:
        """analysis.json (``None`` when the analysis is off)."""
    @property
    def edt(self) -> npt.NDArray[np.float32]:
        """The EDT of the mask (edt.npy)."""
    @property
    def field(self) -> npt.NDArray[np.float64]:
        """G at pixel centres (field.npy)."""
    @property
    def model_mask(self) -> npt.NDArray[np.bool_]:
        """{G >= 1/2} at pixel centres: the model's own mask."""
    @property
    def parts(self) -> list[npt.NDArray[np.bool_]]:
        """The segmenter's parts, one bool mask each."""
    @property
    def observation(self) -> Observation:
        """The observation it was made of."""
    def write(self, dir: StrPath) -> None:
        """Writes the files of ``neusoga run --out dir``, published whole (an existing folder
        must be empty or an earlier run's; ``ValueError`` otherwise, nothing written)."""

def abstract(
    observation: Union[Observation, ArrayLike],
    *,
    image: Optional[npt.NDArray[np.uint8]] = None,
    segmenter: Segmenter = "identity",
    preset: Preset = "default",
    max_error: float = 1.0,
    degree: int = 3,
    radius: Optional[float] = None,
    composition: Composition = "sum",
    sam: Optional[dict[str, Any]] = None,
    betti_check: bool = True,
    max_rings: int = ...,
    world: bool = False,
) -> Abstraction:
    """Runs the pipeline (O -> T -> P -> G -> S) on a mask or an :class:`Observation`, with the
    options of ``neusoga run``. ``sam``: ``{"encoder": path, "decoder": path, "cache": dir,
    "max_prompts": n, "max_points": n}`` for ``segmenter="sam"`` (default: the
    ``$NEUSOGA_SAM_ENCODER``/``$NEUSOGA_SAM_DECODER`` files; ONNX Runtime from
    ``$ORT_DYLIB_PATH``). The interpreter lock is released while it runs.

    Raises ``ValueError`` for bad input (an empty mask, invalid options) with the command
    line's one-line message, ``TypeError`` for unknown options, ``RuntimeError`` when a stage
    fails.
    """

def batch_plan(inputs: Sequence[StrPath], **options: Any) -> list[tuple[PathLike, Optional[str], str]]:
    """The jobs of ``neusoga batch INPUTS``: ``(input, view, stem)``, one per (3-D input, view),
    ``view`` ``None`` for other inputs; raises on invalid options before any work."""

def run_job(
    input: StrPath,
    view: Optional[str],
    stem: str,
    out_dir: StrPath,
    resume: bool = True,
    **options: Any,
) -> list[dict[str, Any]]:
    """Runs one job of :func:`batch_plan` as ``neusoga batch`` does, each observation into
    ``out_dir/STEM-NAME`` published whole; one row per observation (``input``, ``view``,
    ``folder``, ``status``: done/skipped/failed, ``report``: report.json's text, ``error_type``,
    ``error``). Never raises for a failing input."""
