"""Calls the stubs must refuse (tests/python/test_stubs.py): mypy reports each line marked E."""
import biped

biped.simulate(controller=5)  # E: an int is neither a name nor a controller
biped.Simulation().step("ten")  # E: samples is an int
biped.Robot("rabbit").export("sdf")  # E: urdf or mjcf
sim_t: str = biped.Simulation().t  # E: t is a float
