"""The numba cache directory follows the kernel sources."""
from cobotplan import _kernel_cache


def test_cache_dir_is_keyed_by_the_kernel_sources(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    first = _kernel_cache.cache_dir()
    assert first.parent == tmp_path / "cobotplan" and first == _kernel_cache.cache_dir()
    sources = _kernel_cache.kernel_sources()
    assert any(p.name == "_scurve.py" for p in sources) and not any(p.name == "cli.py" for p in sources)
    real = sources[0].read_bytes()
    monkeypatch.setattr(type(sources[0]), "read_bytes",
                        lambda self, _r=real, _p=sources[0]: (_r + b"#") if self == _p else open(self, "rb").read())
    assert _kernel_cache.cache_dir() != first  # any kernel edit: a fresh cache
