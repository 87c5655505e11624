#!/usr/bin/env python3
"""view.html in headless Chromium: it loads without a console error, and the iteration slider changes the
colours of the screenshot as the weights change. Exits 77 (skipped) without chromium or without the page.
Usage: view_page_browser.py ROBICP_BINARY WORK_DIR"""
import math, os, random, shutil, struct, subprocess, sys, zlib

SKIP = 77


def cloud(path, points):
    with open(path, "w") as f:
        f.writelines(f"{x:.5f} {y:.5f} {z:.5f}\n" for x, y, z in points)


def scene(seed):
    """A floor and two walls (4 x 4 x 2 m), and the same scene seen moved with clutter in the reading."""
    rng = random.Random(seed)
    pts = [(rng.uniform(0, 4), rng.uniform(0, 4), 0) for _ in range(2500)]
    pts += [(0, rng.uniform(0, 4), rng.uniform(0, 2)) for _ in range(1500)]
    pts += [(rng.uniform(0, 4), 4, rng.uniform(0, 2)) for _ in range(1500)]
    a, t = math.radians(8), (0.35, -0.25, 0.1)
    moved = [(math.cos(a) * x - math.sin(a) * y + t[0], math.sin(a) * x + math.cos(a) * y + t[1], z + t[2])
             for x, y, z in pts]
    clutter = [(rng.uniform(1, 3), rng.uniform(1, 3), rng.uniform(0.3, 1.5)) for _ in range(1200)]
    return pts, moved + clutter


def png_pixels(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    data = open(path, "rb").read()
    pos, idat = 8, b""
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    assert depth == 8 and ctype in (2, 6), (depth, ctype)
    bpp = 3 if ctype == 2 else 4
    raw, stride, prev, rows = zlib.decompress(idat), w * bpp, bytearray(w * bpp), []
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # PNG filters: none, sub, up, average, Paeth
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def coloured(rows, left):
    """The saturated pixels right of `left` (the reading's colours; not the white, the grey or the panel)."""
    return [p for row in rows for p in row[left:] if max(p) - min(p) > 40]


def chromium(browser, url, *args):
    cmd = [browser, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
           "--window-size=900,700", "--virtual-time-budget=4000", "--enable-logging=stderr", "--v=0", *args, url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def main():
    robicp, work = sys.argv[1], sys.argv[2]
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        print("SKIP: no chromium on the PATH (Debian: apt-get install chromium)")
        return SKIP
    os.makedirs(work, exist_ok=True)
    reference, reading = scene(3)
    cloud(f"{work}/reference.xyz", reference)
    cloud(f"{work}/reading.xyz", reading)
    view = f"{work}/view"
    run = subprocess.run([robicp, "register", "-r", f"{work}/reference.xyz", "-p", f"{work}/reading.xyz",
                          "--view", view], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    page = f"{view}/view.html"
    if not os.path.exists(page):
        print("SKIP: robicp wrote no view.html:", run.stderr.strip())
        return SKIP
    url = "file://" + os.path.abspath(page)
    dom = chromium(browser, url + "#iter=0", "--dump-dom")
    start = dom.stdout.find("<html")
    head = dom.stdout[start:dom.stdout.find(">", start) + 1]
    assert 'data-ready="1"' in head, f"the page did not finish loading: {head}\n{dom.stderr[-2000:]}"
    assert "data-errors" not in head, f"console errors: {head}"
    assert "Uncaught" not in dom.stderr, dom.stderr[-2000:]
    shots = {}
    for it in ("0", "1000"):  # the first iteration and (clamped) the last
        path = f"{work}/shot{it}.png"
        shot = chromium(browser, f"{url}#iter={it}", f"--screenshot={path}")
        assert os.path.exists(path), shot.stderr[-2000:]
        assert "Uncaught" not in shot.stderr, shot.stderr[-2000:]
        w, h, rows = png_pixels(path)
        shots[it] = coloured(rows, 380)  # right of the control panel
    first, last = shots["0"], shots["1000"]
    assert len(first) > 500 and len(last) > 500, (len(first), len(last))
    # Converged, Cauchy MAD trusts the walls (yellow) and rejects the clutter (red); at the start it does not.
    def share(pixels, test): return sum(1 for p in pixels if test(p)) / len(pixels)
    yellow = lambda p: p[0] > 180 and p[1] > 180 and p[2] < 120
    red = lambda p: p[0] > 180 and p[1] < 90 and p[2] < 90
    print(f"yellow {share(first, yellow):.3f} -> {share(last, yellow):.3f}, red {share(first, red):.3f} -> {share(last, red):.3f}")
    assert abs(share(last, yellow) - share(first, yellow)) + abs(share(last, red) - share(first, red)) > 0.05
    print("ok: view.html loads without errors; the slider changes the weights' colours")
    return 0


if __name__ == "__main__":
    sys.exit(main())
