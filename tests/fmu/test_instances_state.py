"""Instances are independent (two stepped in turn = each alone), variable communication steps
follow the core exactly, and FMU states (get/set, serialize/deserialize) roll back exactly."""
import unittest

import numpy as np

import fmutest as ft


class Instances(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()
        cls.dirs = {v: ft.extract(f) for v, f in ft.FMUS.items()}
        cls.a = ft.input_rows(ft.signal(stop_time=0.6, h=1e-3))
        cls.b = ft.input_rows(ft.signal(stop_time=0.6, h=1e-3, alpha_mean=25.0, alpha_amp=10.0, freq_hz=3.0))

    def run_alone(self, version, rows, h=1e-3, name="alone"):
        s = ft.Slave(version, self.dirs[version], name)
        out = [s.initialize(rows[0])] + [s.step(h, r) for r in rows[:-1]]
        s.free()
        return np.array(out)

    def test_two_instances_in_turn_equal_each_alone(self):
        for version in ft.FMUS:
            with self.subTest(version=version):
                sa = ft.Slave(version, self.dirs[version], "A")
                sb = ft.Slave(version, self.dirs[version], "B")
                oa, ob = [sa.initialize(self.a[0])], [sb.initialize(self.b[0])]
                for ra, rb in zip(self.a[:-1], self.b[:-1]):
                    oa.append(sa.step(1e-3, ra))
                    ob.append(sb.step(1e-3, rb))
                sa.free()
                sb.free()
                np.testing.assert_array_equal(np.array(oa), self.run_alone(version, self.a))
                np.testing.assert_array_equal(np.array(ob), self.run_alone(version, self.b))
                self.assertGreater(np.max(np.abs(np.array(oa) - np.array(ob))), 1e-3)

    def test_variable_step_sizes_follow_the_core(self):
        rng = np.random.default_rng(7)
        hs = rng.uniform(2e-4, 5e-3, size=300)
        rows = self.a[: len(hs) + 1]
        for version in ft.FMUS:
            with self.subTest(version=version):
                s = ft.Slave(version, self.dirs[version], "var")
                out = [s.initialize(rows[0])] + [s.step(h, r) for h, r in zip(hs, rows[1:])]
                s.free()
                ref = ft.reference([(0.0, *rows[0])] + [(h, *r) for h, r in zip(hs, rows[1:])])
                ft.assert_close(self, np.array(out), ref[:, :4], 1e-12, "variable steps")


class FmuState(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()
        cls.dirs = {v: ft.extract(f) for v, f in ft.FMUS.items()}
        cls.rows = ft.input_rows(ft.signal(stop_time=0.8, h=1e-3))

    def test_get_set_and_serialize_roll_back_exactly(self):
        for version in ft.FMUS:
            with self.subTest(version=version):
                s = ft.Slave(version, self.dirs[version], "state")
                s.initialize(self.rows[0])
                for r in self.rows[:400]:
                    s.step(1e-3, r)
                t_saved = s.t
                st = s.get_state()
                blob = s.serialize(st)
                first = [s.step(1e-3, r) for r in self.rows[400:700]]

                s.set_state(st)
                s.t = t_saved
                again = [s.step(1e-3, r) for r in self.rows[400:700]]
                np.testing.assert_array_equal(np.array(first), np.array(again))

                # Deserialized into a different, fresh instance: same continuation.
                other = ft.Slave(version, self.dirs[version], "other")
                st2 = other.deserialize(blob)
                other.set_state(st2)
                other.t = t_saved
                third = [other.step(1e-3, r) for r in self.rows[400:700]]
                np.testing.assert_array_equal(np.array(first), np.array(third))
                self.assertEqual(bytes(other.serialize(st2)), bytes(blob))
                other.free_state(st2)
                other.free()
                s.free_state(st)
                s.free()

    def test_serialized_state_holds_no_pointers(self):
        # Two instances in the same state at different heap addresses serialize identically.
        for version in ft.FMUS:
            with self.subTest(version=version):
                blobs = []
                for name in ["p", "q"]:
                    s = ft.Slave(version, self.dirs[version], name)
                    s.initialize(self.rows[0])
                    for r in self.rows[:50]:
                        s.step(1e-3, r)
                    st = s.get_state()
                    blobs.append(bytes(s.serialize(st)))
                    s.free_state(st)
                    s.free()
                self.assertEqual(blobs[0], blobs[1])


if __name__ == "__main__":
    unittest.main()
