"""What the server benchmarks share: multipart/form-data bodies as `adit localize` sends them,
and percentiles. Standard library only."""
import uuid


def multipart(parts):
    """parts: (name, filename, bytes) -> (content type, body)."""
    boundary = uuid.uuid4().hex
    body = bytearray()
    for name, filename, data in parts:
        body += (f"--{boundary}\r\nContent-Disposition: form-data; name=\"{name}\"; "
                 f"filename=\"{filename}\"\r\nContent-Type: application/octet-stream\r\n\r\n"
                 ).encode()
        body += data + b"\r\n"
    body += f"--{boundary}--\r\n".encode()
    return f"multipart/form-data; boundary={boundary}", bytes(body)


def percentile(values, q):
    """The q-th percentile (nearest rank) of `values`; None when there are none."""
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q / 100.0 * (len(v) - 1))))] if v else None
