py.install_sources(
  '__init__.py',
  '__main__.py',
  '_dispatch.py',
  '_errors.py',
  '_status.py',
  'axis_angle.py',
  'cli.py',
  'coordinates.py',
  'euler.py',
  'matrices.py',
  'plot.py',
  'quaternions.py',
  subdir: 'rigidkit',
)
py.install_sources(
  '_xp/__init__.py',
  '_xp/_common.py',
  '_xp/axis_angle.py',
  '_xp/coordinates.py',
  '_xp/euler.py',
  '_xp/matrices.py',
  '_xp/quaternions.py',
  subdir: 'rigidkit/_xp',
)
py.install_sources('_kernels/__init__.py', subdir: 'rigidkit/_kernels')

py.extension_module(
  '_gufuncs',
  '_kernels/module.cpp',
  '_kernels/gu_matrix.cpp',
  '_kernels/gu_quat.cpp',
  '_kernels/gu_axis_angle.cpp',
  '_kernels/gu_coords.cpp',
  '_kernels/gu_euler.cpp',
  dependencies: [numpy_dep, dependency('threads')],
  cpp_args: kernel_args,
  install: true,
  subdir: 'rigidkit/_kernels',
)
