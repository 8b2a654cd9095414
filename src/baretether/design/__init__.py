"""The optimization module (BETsMA's): the tape geometry minimizing Π = N_c·m_c/M_s
(:mod:`baretether.design.optimize`)."""
