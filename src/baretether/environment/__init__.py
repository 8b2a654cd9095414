"""Environment models: time and frames, geomagnetic field, ionosphere, atmosphere, solar activity,
debris flux."""
