# FindTorch: libtorch from Debian's libtorch-dev (1.13). Its TorchConfig.cmake drags in the whole
# Caffe2 export set (CUDA fixes, Python, gflags/glog targets); the C++ API needs only three
# shared libraries and two include roots. Provides the imported target Torch::Torch.
find_path(TORCH_INCLUDE_DIR torch/script.h)
find_path(TORCH_API_INCLUDE_DIR torch/torch.h PATH_SUFFIXES torch/csrc/api/include)
find_library(TORCH_LIBRARY torch)
find_library(TORCH_CPU_LIBRARY torch_cpu)
find_library(TORCH_C10_LIBRARY c10)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Torch REQUIRED_VARS TORCH_LIBRARY TORCH_CPU_LIBRARY TORCH_C10_LIBRARY
                                  TORCH_INCLUDE_DIR TORCH_API_INCLUDE_DIR)
if(Torch_FOUND AND NOT TARGET Torch::Torch)
  add_library(Torch::Torch INTERFACE IMPORTED)
  # libtorch.so is a thin front whose operators live in libtorch_cpu.so and register themselves
  # at load time: --no-as-needed keeps both even though our code names no symbol of the first.
  set_target_properties(Torch::Torch PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${TORCH_INCLUDE_DIR};${TORCH_API_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES
      "-Wl,--no-as-needed;${TORCH_LIBRARY};${TORCH_CPU_LIBRARY};${TORCH_C10_LIBRARY};-Wl,--as-needed")
endif()
mark_as_advanced(TORCH_INCLUDE_DIR TORCH_API_INCLUDE_DIR TORCH_LIBRARY TORCH_CPU_LIBRARY TORCH_C10_LIBRARY)
