# Type stubs of the engine module (src/python/module.cpp); use the package volray.
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

class Error(Exception): ...

class Volume:
    @staticmethod
    def read(path: str) -> Volume: ...
    @staticmethod
    def from_grid(data: np.ndarray, spacing: Sequence[float], origin: Sequence[float],
                  direction: Sequence[Sequence[float]], source: str,
                  keep: object = None) -> Volume: ...
    @staticmethod
    def from_affine(data: np.ndarray, affine: Sequence[Sequence[float]], source: str,
                    keep: object = None) -> Volume: ...
    shares_memory: bool
    dims: Tuple[int, int, int]
    spacing: Tuple[float, float, float]
    origin: Tuple[float, float, float]
    direction: List[List[float]]
    value_range: Tuple[float, float]
    units: str

class Renderer:
    def __init__(self, backend: str) -> None: ...
    def render(self, volume: Volume, scene_json: str, source: str, base_dir: str,
               settings: List[Tuple[str, str]], memory: Dict[str, Volume],
               name: str) -> Tuple[np.ndarray, str, Optional[np.ndarray]]: ...
    uploads: int

def reference(volume: Volume, scene_json: str, source: str, base_dir: str,
              settings: List[Tuple[str, str]], memory: Dict[str, Volume],
              tolerance: float) -> np.ndarray: ...
def slice(volume: Volume, scene_json: str, source: str, base_dir: str,
          settings: List[Tuple[str, str]], memory: Dict[str, Volume], plane: str,
          positions: List[float], count: int, size: Tuple[int, int],
          annotate: bool) -> Tuple[np.ndarray, str]: ...
def compare(a: np.ndarray, b: np.ndarray) -> dict: ...
def write_image(path: str, image: np.ndarray, description: str) -> None: ...
def read_image(path: str) -> np.ndarray: ...
def volume_stem(path: str) -> str: ...
def check_scene(scene_json: str, source: str, base_dir: str) -> str: ...
