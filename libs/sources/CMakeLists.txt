# What changes from frame to frame in a scene (probe sequences, ball videos, plates and their poses, the
# automatic match), shared by `arlight render` and `arlight view`.
arlight_add_module(sources
  SOURCES src/SceneSources.cpp
  PUBLIC_DEPS arlight::capture arlight::render arlight::post
  PRIVATE_DEPS arlight::capture_gpu)
