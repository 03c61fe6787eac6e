"""The numba cache guard: a changed kernel module clears every cached kernel of the package once."""

from skillgrade._numba_cache import cache_files, ensure_fresh, kernel_sources


def package_with_a_cached_kernel(root):
    (root / "sub" / "__pycache__").mkdir(parents=True)
    (root / "kernel.py").write_text("import numba\n\n@numba.njit(cache=True)\ndef f(x):\n    return x\n")
    (root / "plain.py").write_text("X = 1\n")
    (root / "sub" / "caller.py").write_text("from numba import njit\n")
    cached = root / "sub" / "__pycache__" / "caller.g-3.py311.nbi"
    cached.write_bytes(b"index")
    return cached


def test_a_changed_kernel_module_clears_the_whole_cache_once(tmp_path):
    cached = package_with_a_cached_kernel(tmp_path)
    assert sorted(p.name for p in kernel_sources(tmp_path)) == ["caller.py", "kernel.py"]
    assert ensure_fresh(tmp_path) and not cached.exists()  # no stamp yet: nothing is trusted
    cached.write_bytes(b"index")
    assert not ensure_fresh(tmp_path) and cached.exists()  # unchanged sources: the cache stays
    (tmp_path / "plain.py").write_text("X = 2\n")
    assert not ensure_fresh(tmp_path) and cached.exists()  # a module without kernels
    (tmp_path / "kernel.py").write_text("import numba\n\n@numba.njit(cache=True)\ndef f(x):\n    return 2 * x\n")
    assert ensure_fresh(tmp_path) and not cached.exists()  # the callee changed: the caller goes too
    assert cache_files(tmp_path) == []
