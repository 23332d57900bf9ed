"""The package holds the build's native modules (_stewart, _sim): a wheel of this platform and
this Python, not a pure one."""
from setuptools import setup
from setuptools.dist import Distribution


class NativeDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(distclass=NativeDistribution)
