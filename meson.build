project(
  'rigidkit',
  'cpp',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.4.0',
  default_options: ['cpp_std=c++17', 'buildtype=release', 'b_ndebug=if-release', 'warning_level=2'],
)

py = import('python').find_installation(pure: false)
numpy_dep = dependency('numpy', version: '>= 2.0')

cpp = meson.get_compiler('cpp')
# IEEE semantics are part of the accuracy budgets: no -ffast-math.  errno is
# never read (errors are reported through the IEEE flags), so sqrt inlines;
# no contraction into FMA, so that results are the same on every platform.
kernel_args = cpp.get_supported_arguments('-fno-math-errno', '-ffp-contract=off', '-Wno-psabi')

subdir('src/rigidkit')
