"""The Python side of tests/lcm_peer.rs: the real LCM peer.

Runs against Python modules that `lcm-gen -p` generated into GEN_DIR and
speaks JSON on stdin/stdout, so that the Rust test decides what is compared:

  peer.py GEN_DIR fingerprints       -> {"pkg.type": fingerprint, ...}
  peer.py GEN_DIR encode   < samples -> {"name": hex of type.encode(), ...}
  peer.py GEN_DIR decode   < encoded -> {"name": fields of type.decode(), ...}
  peer.py GEN_DIR readlog  PATH      -> [{"channel", "timestamp", "type", "fields"}]
  peer.py GEN_DIR writelog PATH < samples   (an lcm.EventLog, one event each)
  peer.py GEN_DIR udpm-client URL N         -> {"rtt_us": [...], "echoes": [...]}
      (tests/udpm_netns.rs: sends compliance commands 1..N, one at a time, to
      the Rust echo node and collects the robot states it answers with)

samples: {"name": {"type": "pkg.type", "fields": {...}}}; encoded:
{"name": {"type": "pkg.type", "hex": "..."}}.
"""

import importlib
import inspect
import json
import re
import sys


def lcm_class(type_name):
    package, short = type_name.rsplit(".", 1)
    return getattr(importlib.import_module(package), short)


def struct_members(cls):
    """{member: type name} for members whose type is a struct.

    Older lcm-gen (Debian's 1.3.1) emits no `__typenames__`, so this reads
    the generated `_decode_one`, which names the type of every struct member.
    """
    source = inspect.getsource(sys.modules[cls.__module__])
    package = cls.__module__.rsplit(".", 1)[0]
    found = {}
    for member, type_name in re.findall(r"self\.(\w+)(?: = |\.append\()([\w.]+)\._decode_one\(buf\)", source):
        found[member] = type_name if "." in type_name else f"{package}.{type_name}"
    return found


def build(type_name, fields):
    cls = lcm_class(type_name)
    structs = struct_members(cls)
    msg = cls()
    for name in cls.__slots__:
        setattr(msg, name, build_value(structs.get(name), fields[name]))
    return msg


def build_value(struct_type, value):
    # Primitive arrays stay lists: the generated code packs lists of numbers
    # (and `bytearray(list)` for byte arrays).
    if struct_type is None:
        return value
    if isinstance(value, list):
        return [build_value(struct_type, v) for v in value]
    return build(struct_type, value)


def fields_of(msg):
    return {name: value_of(getattr(msg, name)) for name in msg.__slots__}


def value_of(value):
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, (list, tuple)):
        return [value_of(v) for v in value]
    if hasattr(value, "__slots__") and hasattr(value, "_encode_one"):
        return fields_of(value)
    return value


def all_types(gen_dir):
    import pathlib
    for path in sorted(pathlib.Path(gen_dir).glob("*/*.py")):
        if path.name != "__init__.py":
            yield f"{path.parent.name}.{path.stem}"


def udpm_command(sequence):
    """The command the echo node answers; tests/udpm_netns.rs checks the echo."""
    phd = importlib.import_module("phd")
    c = phd.compliance_command_t()
    c.time_us = 1000 * sequence
    c.sequence = sequence
    c.reference.position_mm = [float(sequence), 2.0, 3.0]
    c.frame = phd.compliance_command_t.FRAME_CONTACT
    c.stiffness_n_per_mm = [0.8, 1.2, 0.8]
    c.nominal_force_n = [0.0, 0.0, 0.5 * sequence]
    c.gripper_closed = sequence % 2 == 0
    return c.encode()


def udpm_client(url, n):
    import time
    import lcm
    phd = importlib.import_module("phd")
    bus = lcm.LCM(url)
    states = []
    bus.subscribe("PHD_ROBOT_STATE", lambda channel, data: states.append(
        (time.perf_counter(), phd.robot_state_t.decode(data))))
    # Until the echo node (started just before us) has subscribed, commands
    # are lost: repeat sequence 0 until it answers.
    deadline = time.monotonic() + 15
    while not states:
        if time.monotonic() > deadline:
            raise SystemExit("udpm-client: the echo node never answered")
        bus.publish("PHD_COMPLIANCE_COMMAND", udpm_command(0))
        bus.handle_timeout(50)
    rtt_us, echoes = [], []
    for sequence in range(1, n + 1):
        states.clear()
        sent = time.perf_counter()
        bus.publish("PHD_COMPLIANCE_COMMAND", udpm_command(sequence))
        echo = None
        while echo is None:
            if time.perf_counter() - sent > 2:
                raise SystemExit(f"udpm-client: no echo of command {sequence}")
            bus.handle_timeout(100)
            echo = next(((t, s) for t, s in states if s.sequence == sequence), None)
        rtt_us.append((echo[0] - sent) * 1e6)
        echoes.append(fields_of(echo[1]))
    bus.publish("PHD_COMPLIANCE_COMMAND", udpm_command(-1))
    return {"rtt_us": rtt_us, "echoes": echoes}


def main():
    gen_dir, command = sys.argv[1], sys.argv[2]
    sys.path.insert(0, gen_dir)
    if command == "fingerprints":
        out = {t: lcm_class(t)._get_hash_recursive([]) for t in all_types(gen_dir)}
    elif command == "encode":
        samples = json.load(sys.stdin)
        out = {n: build(s["type"], s["fields"]).encode().hex() for n, s in samples.items()}
    elif command == "decode":
        encoded = json.load(sys.stdin)
        out = {n: fields_of(lcm_class(e["type"]).decode(bytes.fromhex(e["hex"])))
               for n, e in encoded.items()}
    elif command == "readlog":
        import lcm
        by_fingerprint = {lcm_class(t)._get_packed_fingerprint(): t for t in all_types(gen_dir)}
        out = []
        for event in lcm.EventLog(sys.argv[3], "r"):
            type_name = by_fingerprint.get(event.data[:8])
            fields = fields_of(lcm_class(type_name).decode(event.data)) if type_name else None
            out.append({"channel": event.channel, "timestamp": event.timestamp,
                        "type": type_name, "fields": fields})
    elif command == "writelog":
        import lcm
        samples = json.load(sys.stdin)
        log = lcm.EventLog(sys.argv[3], "w", overwrite=True)
        for i, (name, s) in enumerate(samples.items()):
            log.write_event(1_000_000 + i, name, build(s["type"], s["fields"]).encode())
        log.close()
        out = len(samples)
    elif command == "udpm-client":
        out = udpm_client(sys.argv[3], int(sys.argv[4]))
    else:
        raise SystemExit(f"peer.py: unknown command {command}")
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
