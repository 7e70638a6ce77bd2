#!/usr/bin/python3
# Usage (python3-numpy; validation and training words only, never held out):
#   check_duration_tables.py words WORDS.tsv
#   check_duration_tables.py jobs WORDS.tsv CACHE/<voice>.train-whole.tsv JOBS.tsv [EVERY_VAL EVERY_TRAIN]
#   tr '\n' '\0' < JOBS.tsv | xargs -0 -P2 -n1 sh -c 'id="${0%%	*}"; dubravka speech say "${0#*	}" \
#       --voice en+f3 --rate 175 --events EV/$id.jsonl > /dev/null'
#   check_duration_tables.py events WORDS.tsv EV
"""Would per-phoneme duration tables (espeak-ng's CalcLengths: a phoneme's length by stress and clause-final
lengthening) tell the word-timing network anything about clause-final words? Checked offline, before any
network change, against the validation network's own errors (train-timing --validate --words F).
`words`: tables estimated by ridge regression of word durations on phoneme counts (phoneme, stress, in the
last syllable, kind of end), 5-fold by utterance, so every prediction is out of sample.
`events`: tables from espeak-ng's real phoneme events of training utterances (`dubravka speech say --events`,
said each in a fresh process like the measurements), the validation utterances' clause-final durations split
into speech and pause."""
import os, sys, glob, json, collections
import numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validation_words import load, phon, end_of, kind, share


def last_syllable(vowel_flags):
    """Index where the last syllable starts: its vowel, with one consonant before it."""
    vs = [i for i, v in enumerate(vowel_flags) if v]
    if not vs: return 0
    lv = vs[-1]
    return lv - 1 if lv > 0 and not vowel_flags[lv - 1] else lv


def report_words(path):
    rows, utts = load(path)
    for i, r in enumerate(rows):
        rs = utts[r['utterance']]
        nxt = rs[r['index'] + 1] if r['index'] + 1 < len(rs) else None
        r['kind'] = kind(r, nxt)
        r['ph'] = phon(r['phonemes'])
    base, n = share(utts, lambda r: r['ours'])
    print(f'validation words {n}, network within 80 ms {base:.2f} %')

    def feats(r, mode):
        ctx = {'dot-nonend': 'sent-end', '': 'plain'}.get(r['kind'], r['kind'])
        ph = r['ph']
        ls = last_syllable([p[2] for p in ph])
        f = collections.Counter({'bias|' + ctx: 1})
        for i, (m, st, v) in enumerate(ph):
            f[m] += 1  # back-off to the phoneme alone
            if mode == 'flat': f[f'{m}|{st}'] += 1
            elif mode == 'ctx': f[f'{m}|{st}|{ctx}'] += 1
            else: f[f'{m}|{st}|{int(i >= ls)}|{ctx}'] += 1
        return f

    def fit(mode, lam, target):
        allf = [feats(r, mode) for r in rows]
        idx = {k: i for i, k in enumerate(sorted({k for f in allf for k in f}))}
        X = np.zeros((len(rows), len(idx)))
        for j, f in enumerate(allf):
            for k, v in f.items(): X[j, idx[k]] = v
        y = np.array([target(r) for r in rows])
        fold = np.array([r['utterance'] % 5 for r in rows])
        pred = np.zeros(len(rows))
        for k in range(5):
            tr = fold != k
            w = np.linalg.solve(X[tr].T @ X[tr] + lam * np.eye(len(idx)), X[tr].T @ y[tr])
            pred[~tr] = X[~tr] @ w
        for r, p in zip(rows, pred): r['pred'] = p

    final = [r for r in rows if r['kind']]
    plain = [r for r in rows if not r['kind']]
    net = np.array([r['ours'] - r['actual'] for r in final])
    print(f'network mean abs duration error: clause-final {np.abs(net).mean()*1e3:.1f} ms, plain '
          f'{np.mean([abs(r["ours"] - r["actual"]) for r in plain])*1e3:.1f} ms')
    print('tables keyed by phoneme and stress (flat), and the kind of end (ctx), and the last syllable (syl):')
    for mode in ('flat', 'ctx', 'syl'):
        for lam in (1.0, 10.0):
            fit(mode, lam, lambda r: r['actual'])
            tab = np.array([r['pred'] - r['actual'] for r in final])
            s, _ = share(utts, lambda r: r['pred'] if r['kind'] else r['ours'])
            print(f'  {mode:4s} lambda {lam:4.0f}: clause-final abs {np.abs(tab).mean()*1e3:5.1f} ms (errors correlate '
                  f'{np.corrcoef(tab, net)[0, 1]:.2f} with the network\'s), plain '
                  f'{np.mean([abs(r["pred"] - r["actual"]) for r in plain])*1e3:5.1f} ms; whole with the tables\' clause-final '
                  f'durations {s:.2f} %')
    print('the network\'s residual fitted on the same counts (what a table input could add), clause-final words:')
    for mode in ('ctx', 'syl'):
        for lam in (10.0, 100.0, 300.0):
            fit(mode, lam, lambda r: r['actual'] - r['ours'])
            e = np.array([r['ours'] + r['pred'] - r['actual'] for r in final])
            s, _ = share(utts, lambda r: r['ours'] + r['pred'] if r['kind'] else r['ours'])
            print(f'  {mode:4s} lambda {lam:4.0f}: clause-final abs {np.abs(e).mean()*1e3:5.1f} ms, whole {s:.2f} % (base {base:.2f})')


def write_jobs(words, whole_cache, out, every_val=3, every_train=20):
    """Validation utterances (their words joined) and training utterances of the cache (the rest)."""
    rows, utts = load(words)
    val = {u: ' '.join(r['word'] for r in rs) for u, rs in utts.items()}
    texts = [l.split('\t')[0] for l in open(whole_cache).read().split('\n')[1:] if l]
    train = [t for t in texts if t not in set(val.values())]
    with open(out, 'w') as o:
        v = [f'v{u}\t{val[u]}' for u in sorted(val)][::every_val]
        t = [f't{k}\t{train[k]}' for k in range(0, len(train), every_train)]
        for i in range(max(len(v), len(t))):  # interleaved, so a partial run has both
            for s in (v, t):
                if i < len(s): o.write(s[i] + '\n')


def load_events(fn):
    """Words of one `say --events` file: text, onset, end of speech, next onset, phonemes, the pause after."""
    W, P = [], []
    for l in open(fn):
        e = json.loads(l)
        if e['type'] == 'word': W.append(e)
        elif e['type'] == 'phoneme': P.append(e)
    ws = []
    for i, w in enumerate(W):
        nxt = W[i + 1]['start'] if i + 1 < len(W) else None
        inside = lambda p: w['start'] - 1e-4 <= p['start'] < w['end'] - 1e-4
        after = lambda p: p['start'] >= w['end'] - 1e-4 and (nxt is None or p['start'] < nxt - 1e-4)
        ws.append(dict(text=w['text'], start=w['start'], end=w['end'], nxt=nxt,
                       ph=[(p['name'], p['end'] - p['start']) for p in P if inside(p) and p['name'][:1] != '_'],
                       pause=sum(p['end'] - p['start'] for p in P if after(p) and p['name'][:1] == '_')))
    return ws


def mark_of(ws, i):
    """'last' (no onset after it), ',' (before , ; :), '.' (before . ? !) or 'plain'."""
    if i + 1 == len(ws): return 'last'
    e = end_of(ws[i]['text'])
    return ',' if e in (',', ';', ':', '...') else '.' if e in ('.', '?', '!') else 'plain'


def report_events(words, folder):
    tab, flat, gaps = collections.defaultdict(list), collections.defaultdict(list), collections.defaultdict(list)
    train = sorted(glob.glob(os.path.join(folder, 't*.jsonl')))
    for fn in train:
        ws = load_events(fn)
        for i, w in enumerate(ws):
            c = mark_of(ws, i)
            ls = last_syllable([n[:1] in 'aeiouAEIOUV03@' for n, _ in w['ph']])
            for k, (n, d) in enumerate(w['ph']):
                tab[(n, k >= ls, c)].append(d), flat[n].append(d)
            if c in (',', '.'): gaps[end_of(w['text'])[-1:]].append(w['nxt'] - w['end'])
    mean = {k: np.mean(v) for k, v in tab.items() if len(v) >= 3}
    fmean = {k: np.mean(v) for k, v in flat.items()}
    gap_of = {k: np.mean(v) for k, v in gaps.items()}

    def table_speech(w, c):
        ls = last_syllable([n[:1] in 'aeiouAEIOUV03@' for n, _ in w['ph']])
        return sum(mean.get((n, k >= ls, c), fmean.get(n, 0.07)) for k, (n, _) in enumerate(w['ph']))

    print(f'{len(train)} training utterances said; pause after the mark, mean / sd (ms): ' +
          ', '.join(f'"{k}" {np.mean(v)*1e3:.0f} / {np.std(v)*1e3:.0f} ({len(v)})' for k, v in sorted(gaps.items())))
    rows, utts = load(words)
    said = []
    for fn in sorted(glob.glob(os.path.join(folder, 'v*.jsonl'))):
        u = int(os.path.basename(fn)[1:-6])
        ws = load_events(fn)
        if len(ws) == len(utts[u]): said.append((u, ws))
    print(f'{len(said)} validation utterances said with as many words as the words file')
    by = collections.defaultdict(list)
    for u, ws in said:
        for i, (w, r) in enumerate(zip(ws, utts[u])):
            c = mark_of(ws, i)
            if c == 'last': continue
            by[c].append(dict(err=r['ours'] - r['actual'], actual=r['actual'], ev=w['nxt'] - w['start'],
                              speech=w['end'] - w['start'], gap=w['nxt'] - w['end'], tab=table_speech(w, c)))
    for c in (',', '.', 'plain'):
        a = lambda k: np.array([x[k] for x in by[c]])
        err, sp, gap, tb = a('err'), a('speech'), a('gap'), a('tab')
        if not len(err): continue
        X = np.c_[np.ones(len(tb)), tb]
        fitted = err - X @ np.linalg.lstsq(X, err, rcond=None)[0]
        print(f'[{c}] {len(err)} words: network abs error {np.abs(err).mean()*1e3:.1f} ms (events against the cache '
              f'{np.abs(a("ev") - a("actual")).mean()*1e3:.1f} ms); speech {sp.mean()*1e3:.0f} ms (sd {sp.std()*1e3:.0f}), '
              f'pause {gap.mean()*1e3:.0f} ms (sd {gap.std()*1e3:.0f}); network error correlates {np.corrcoef(err, sp)[0, 1]:+.2f} '
              f'with the speech part, {np.corrcoef(err, gap)[0, 1]:+.2f} with the pause; table speech error '
              f'{np.abs(tb - sp).mean()*1e3:.1f} ms; network error after an in-sample fit on the table sum '
              f'{np.abs(fitted).mean()*1e3:.1f} ms')

    def whole(variant):
        n = ok = 0
        for u, ws in said:
            onset = 0.0
            for i, (w, r) in enumerate(zip(ws, utts[u])):
                if i > 0 and r['counted']:
                    n, ok = n + 1, ok + (abs(onset - r['actual_onset']) <= 0.080)
                d, c = r['ours'], mark_of(ws, i)
                if c in (',', '.'):
                    speech, gap = w['end'] - w['start'], w['nxt'] - w['end']
                    d = {'network': d, 'real speech, mean pause of its mark': speech + gap_of.get(end_of(w['text'])[-1:], gap),
                         'table speech, real pause': table_speech(w, c) + gap, 'exact': r['actual']}[variant]
                onset += d
        return 100.0 * ok / max(n, 1), n
    for v in ('network', 'real speech, mean pause of its mark', 'table speech, real pause', 'exact'):
        s, n = whole(v)
        print(f'whole within 80 ms, {n} words of these utterances, clause-final durations from {v}: {s:.2f} %')


if __name__ == '__main__':
    if len(sys.argv) >= 3 and sys.argv[1] == 'words': report_words(sys.argv[2])
    elif len(sys.argv) >= 5 and sys.argv[1] == 'jobs': write_jobs(sys.argv[2], sys.argv[3], sys.argv[4], *map(int, sys.argv[5:7]))
    elif len(sys.argv) >= 4 and sys.argv[1] == 'events': report_events(sys.argv[2], sys.argv[3])
    else: sys.exit(__doc__)
